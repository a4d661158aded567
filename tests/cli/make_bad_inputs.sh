#!/bin/sh
# make_bad_inputs.sh GOOD_SEQUENCE SOURCE_DIR OUT
# Derives the bad sequences of the CLI's bad-input tests (issue 12, item 3; the ctest cases
# and tools/reliability/bad_inputs.sh, which runs more of them) from a good
# synthetic one (3 frames, depth and colour): each folder OUT/<case> is the good sequence,
# hard-linked, with one file replaced (never edited in place, which would change the good
# one too). The damage is in the second frame where it is a frame's, so that a reader that
# checks lazily has already done some work when it meets it.
set -eu
good=$1
src=$2
data=$src/tests/data/bad_inputs
out=$3
rm -rf "$out"
mkdir -p "$out"

variant() {
  cp -al "$good" "$out/$1"
  echo "$out/$1"
}
# The second entry of a list file (depth.txt or rgb.txt), as a path in the sequence.
second_entry() { grep -v '^#' "$1/$2" | sed -n 2p | cut -d' ' -f2; }
# Replaces FILE by the output of a command (a new inode: the good sequence keeps its file).
replace() {
  file=$1
  shift
  "$@" > "$file.new"
  rm -f "$file"
  mv "$file.new" "$file"
}

depth2=$(second_entry "$good" depth.txt)
rgb2=$(second_entry "$good" rgb.txt)
first_rgb=$(grep -v '^#' "$good/rgb.txt" | sed -n 1p | cut -d' ' -f2)

s=$(variant missing_depth_frame); rm "$s/$depth2"
s=$(variant truncated_depth_png); replace "$s/$depth2" head -c 300 "$good/$depth2"
s=$(variant depth_png_8bit_colour); replace "$s/$depth2" cat "$good/$first_rgb"
s=$(variant depth_png_wrong_size); replace "$s/$depth2" cat "$data/depth_8x8.png"
s=$(variant depth_png_huge_header); replace "$s/$depth2" cat "$data/depth_huge_header.png"
s=$(variant depth_png_is_text); replace "$s/$depth2" cat "$good/depth.txt"
s=$(variant truncated_rgb_png); replace "$s/$rgb2" head -c 300 "$good/$rgb2"
s=$(variant truncated_calibration); replace "$s/calibration.json" head -c 120 "$good/calibration.json"
s=$(variant calibration_is_a_png); replace "$s/calibration.json" cat "$good/$first_rgb"
# JSON has no NaN: a writer that prints one makes a malformed file.
s=$(variant calibration_fx_nan); replace "$s/calibration.json" sed '0,/"fx": [-0-9.e]*/s//"fx": NaN/' "$good/calibration.json"
s=$(variant calibration_fx_overflow); replace "$s/calibration.json" sed '0,/"fx": [-0-9.e]*/s//"fx": 1e999/' "$good/calibration.json"
s=$(variant calibration_fy_negative); replace "$s/calibration.json" sed '0,/"fy": [-0-9.e]*/s//"fy": -252.4/' "$good/calibration.json"
s=$(variant calibration_huge_width); replace "$s/calibration.json" sed '0,/"width": [0-9]*/s//"width": 4000000000/' "$good/calibration.json"
s=$(variant depth_list_is_a_png); replace "$s/depth.txt" cat "$good/$first_rgb"
s=$(variant truncated_objects); replace "$s/objects.txt" sh -c "grep -v '^#' '$good/objects.txt' | head -c 60"
s=$(variant groundtruth_nan); replace "$s/groundtruth.txt" sh -c "grep -v '^#' '$good/groundtruth.txt' | sed '2s/^\([^ ]*\) [^ ]*/\1 nan/'"
s=$(variant truncated_imu); replace "$s/imu.txt" sh -c "grep -v '^#' '$good/imu.txt' | head -c 50"
# Files of the other readers.
head -c 2000 "$src/assets/models/bobbin.glb" > "$out/truncated_bobbin.glb"
head -c 3000 "$src/tests/data/maps/version1.vklm" > "$out/truncated_map.vklm"
# Cut inside its second line.
grep -v '^#' "$good/groundtruth.txt" | head -c 100 > "$out/truncated_trajectory.txt"
head -c 200 "$src/assets/missions/wheelbarrow.json" > "$out/truncated_mission.json"
echo "bad inputs in $out"
