# Bad input through the command line (issue 12, item 3): for the readers that vkloco's
# commands reach, files that are truncated, of the wrong kind, with huge counts in their
# headers, with NaN, overflowing or negative intrinsics, a depth PNG of the wrong size or
# bit depth, a frame listed but missing. Each must give exit status 1 and a message naming
# the file and what was expected, within the time limit, and leave its --out folder with no
# file. The bad files are made from the view tests' 3-frame sequence by make_bad_inputs.sh;
# the few it cannot make are in tests/data/bad_inputs. Included by tests/cli/CMakeLists.txt
# after the view tests' fixture; all of them take about 16 s (0.5 s of each is the program's
# start); tools/reliability/bad_inputs.sh runs more cases outside CI.
set(bad ${CMAKE_CURRENT_BINARY_DIR}/bad_inputs)
set(bad_out ${CMAKE_CURRENT_BINARY_DIR}/bad_inputs_out)
set(bad_data ${PROJECT_SOURCE_DIR}/tests/data/bad_inputs)
add_test(NAME cli.BadInputsMake
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/make_bad_inputs.sh ${view_seq} ${PROJECT_SOURCE_DIR} ${bad})
set_tests_properties(cli.BadInputsMake PROPERTIES FIXTURES_REQUIRED view_sequence FIXTURES_SETUP bad_inputs
                     LABELS cli)

# vkloco_bad_input_test(<name> OUT <folder or empty> EXPECT_OUTPUT <regex> ARGS <arguments>)
function(vkloco_bad_input_test name)
  cmake_parse_arguments(ARG "" "OUT;EXPECT_OUTPUT" "ARGS" ${ARGN})
  add_test(NAME cli.BadInput${name}
           COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:vkloco>;${ARG_ARGS}" "-DEXPECT_OUTPUT=${ARG_EXPECT_OUTPUT}"
                   "-DOUT=${ARG_OUT}" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_clean_failure.cmake)
  set_tests_properties(cli.BadInput${name} PROPERTIES FIXTURES_REQUIRED bad_inputs LABELS cli TIMEOUT 90
                       ENVIRONMENT "VKLOCO_VALIDATION=1;LP_NUM_THREADS=2")
endfunction()

# `vkloco track` on a sequence with one bad file; the sequence's own files are read before
# the GPU starts.
function(vkloco_bad_sequence_test name sequence regex)
  vkloco_bad_input_test(${name} OUT ${bad_out}/${name} EXPECT_OUTPUT "${sequence}/${regex}"
                        ARGS track --sequence ${bad}/${sequence} --model ${bobbin} --init-from-groundtruth
                             --out ${bad_out}/${name})
endfunction()
vkloco_bad_sequence_test(ListedDepthFrameMissing missing_depth_frame
                         "depth.txt:4: listed image depth/0.033333.png does not exist in")
vkloco_bad_sequence_test(TruncatedCalibration truncated_calibration "calibration.json: malformed JSON near depth")
# The byte that is no text is written as \x89, not sent to the terminal.
vkloco_bad_sequence_test(CalibrationThatIsAPng calibration_is_a_png
                         "calibration.json: malformed JSON: .*last read: '\\\\x89'")
vkloco_bad_sequence_test(CalibrationOverflowingFocalLength calibration_fx_overflow
                         "calibration.json: depth.fx must be a finite number, got 1e999")
vkloco_bad_sequence_test(CalibrationNegativeFocalLength calibration_fy_negative
                         "calibration.json: depth.fy must be > 0, got -252.4")
vkloco_bad_sequence_test(CalibrationHugeWidth calibration_huge_width
                         "calibration.json: depth.width must be a 32-bit integer, got 4000000000")
vkloco_bad_sequence_test(GroundTruthNan groundtruth_nan
                         "groundtruth.txt:2: field 2 must be a finite number, got 'nan'")

# A bad second frame: met after the first frame's overlay was written, which the failed
# run removes again.
vkloco_bad_input_test(TruncatedDepthPngLeavesNoOverlay OUT ${bad_out}/TruncatedDepthPng
                      EXPECT_OUTPUT "truncated_depth_png/depth/0.033333.png: the header's 512x512 image cannot be held by a file of 300 bytes"
                      ARGS track --sequence ${bad}/truncated_depth_png --model ${bobbin} --init-from-groundtruth
                           --overlays --out ${bad_out}/TruncatedDepthPng)
# The other bad frames through `vkloco slam` (CPU: a second a run, where track's GPU takes three).
function(vkloco_bad_frame_test name sequence regex)
  vkloco_bad_input_test(${name} OUT ${bad_out}/${name} EXPECT_OUTPUT "${sequence}/${regex}"
                        ARGS slam --sequence ${bad}/${sequence} --out ${bad_out}/${name})
endfunction()
vkloco_bad_frame_test(DepthPngOf8BitColour depth_png_8bit_colour
                      "depth/0.033333.png: expected a 16-bit single-channel depth PNG, got 8-bit RGB")
vkloco_bad_frame_test(DepthPngOfTheWrongSize depth_png_wrong_size
                      "depth/0.033333.png: the image is 8x8, the calibration's depth camera is 512x512")
vkloco_bad_frame_test(DepthPngWithAHugeHeader depth_png_huge_header
                      "depth/0.033333.png: the header's 60000x60000 image cannot be held by a file of 68 bytes")

# Models, maps, trajectories, missions and calibrations of the other commands.
vkloco_bad_input_test(TruncatedGlb OUT ${bad_out}/TruncatedGlb
                      EXPECT_OUTPUT "truncated_bobbin.glb: not a valid glTF 2.0 binary .*the file has 2000"
                      ARGS track --sequence ${view_seq} --model ${bad}/truncated_bobbin.glb --init-from-groundtruth
                           --out ${bad_out}/TruncatedGlb)
vkloco_bad_input_test(PlyWithAHugeVertexCount OUT ${bad_out}/HugePly
                      EXPECT_OUTPUT "huge_count.ply: the PLY data ends early, in element 'vertex' 4"
                      ARGS track --sequence ${view_seq} --model ${bad_data}/huge_count.ply --init-from-groundtruth
                           --out ${bad_out}/HugePly)
vkloco_bad_input_test(TruncatedMap OUT ""
                      EXPECT_OUTPUT "truncated_map.vklm: the map is damaged"
                      ARGS map show ${bad}/truncated_map.vklm)
vkloco_bad_input_test(MapBuildOnATruncatedDepthPng OUT ${bad_out}/MapBuild
                      EXPECT_OUTPUT "truncated_depth_png/depth/0.033333.png: the header's 512x512 image"
                      ARGS map build --sequence ${bad}/truncated_depth_png --out ${bad_out}/MapBuild/map.db)
vkloco_bad_input_test(TruncatedTrajectory OUT ""
                      EXPECT_OUTPUT "truncated_trajectory.txt:2: expected 8 fields 'timestamp tx ty tz qx qy qz qw', got 3"
                      ARGS eval ate ${view_seq}/groundtruth.txt ${bad}/truncated_trajectory.txt)
vkloco_bad_input_test(TruncatedMission OUT ${bad_out}/Mission
                      EXPECT_OUTPUT "truncated_mission.json:7: not valid JSON"
                      ARGS mission ${bad}/truncated_mission.json --perception oracle --out ${bad_out}/Mission)
# JSON has no NaN: the file is malformed, and said to be so where the NaN is.
vkloco_bad_input_test(SynthCalibrationNanFocalLength OUT ${bad_out}/Synth
                      EXPECT_OUTPUT "calibration_fx_nan/calibration.json: malformed JSON near depth.fx"
                      ARGS synth --scenario lab-walk --frames 1 --calibration ${bad}/calibration_fx_nan/calibration.json
                           --out ${bad_out}/Synth)
