# The vkloco programs as a user runs them: exit status and messages, good input and bad.
# PROGRAM names the program's target (default vkloco).
function(vkloco_cli_test name)
  cmake_parse_arguments(ARG "" "EXPECT_RC;EXPECT_OUTPUT;PROGRAM" "ARGS;ENV" ${ARGN})
  if(NOT ARG_PROGRAM)
    set(ARG_PROGRAM vkloco)
  endif()
  add_test(NAME cli.${name}
           COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:${ARG_PROGRAM}>;${ARG_ARGS}"
                   -DEXPECT_RC=${ARG_EXPECT_RC} "-DEXPECT_OUTPUT=${ARG_EXPECT_OUTPUT}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
  set_tests_properties(cli.${name} PROPERTIES
    ENVIRONMENT "VKLOCO_VALIDATION=1;LP_NUM_THREADS=2;${ARG_ENV}")
endfunction()

vkloco_cli_test(DevicesListsLavapipe ARGS devices EXPECT_RC 0 EXPECT_OUTPUT "llvmpipe.*subgroup size")
vkloco_cli_test(DevicesAsJson ARGS devices --json EXPECT_RC 0 EXPECT_OUTPUT "\"subgroup_size\"")
vkloco_cli_test(DevicesLimitsOnLavapipe ARGS devices --limits EXPECT_RC 0
                EXPECT_OUTPUT "llvmpipe.*compute: shared memory [0-9]+ B.*timestamps: [0-9]+ valid bits.*warning: llvmpipe.* is a CPU device: its timestamps measure serialized work")
add_test(NAME cli.DevicesLimitsJson
         COMMAND ${CMAKE_COMMAND} -DVKLOCO=$<TARGET_FILE:vkloco> -P ${CMAKE_CURRENT_SOURCE_DIR}/check_devices_limits_json.cmake)
set_tests_properties(cli.DevicesLimitsJson PROPERTIES ENVIRONMENT "VKLOCO_VALIDATION=1;LP_NUM_THREADS=2")
vkloco_cli_test(SelfcheckPassesValidationClean ARGS selfcheck EXPECT_RC 0
                EXPECT_OUTPUT "ok   validation 0 validation messages.*self-check passed")
vkloco_cli_test(SelfcheckJson ARGS selfcheck --json EXPECT_RC 0 EXPECT_OUTPUT "\"passed\": true")
vkloco_cli_test(DeviceByName ARGS --device llvm selfcheck EXPECT_RC 0 EXPECT_OUTPUT "self-check passed")
vkloco_cli_test(DeviceNameMatchingNothing ARGS --device nosuchgpu selfcheck EXPECT_RC 1
                EXPECT_OUTPUT "error: no Vulkan device name contains 'nosuchgpu'; devices:")
vkloco_cli_test(DeviceIndexOutOfRange ARGS selfcheck --device 9 EXPECT_RC 1
                EXPECT_OUTPUT "error: device index 9 does not exist")
vkloco_cli_test(DeviceFromEnvironment ARGS selfcheck ENV "VKLOCO_DEVICE=nosuchgpu" EXPECT_RC 1
                EXPECT_OUTPUT "'nosuchgpu'")
vkloco_cli_test(NoVulkanDriver ARGS selfcheck ENV "VK_ICD_FILENAMES=/nonexistent/icd.json"
                EXPECT_RC 1 EXPECT_OUTPUT "error: no Vulkan device found")
vkloco_cli_test(NoVulkanLoader ARGS devices ENV "VKLOCO_VULKAN_LIBRARY=/nonexistent/libvulkan.so.1"
                EXPECT_RC 1 EXPECT_OUTPUT "error: no Vulkan loader: cannot open /nonexistent/libvulkan.so.1")
vkloco_cli_test(BadValidationSetting ARGS selfcheck ENV "VKLOCO_VALIDATION=maybe" EXPECT_RC 1
                EXPECT_OUTPUT "VKLOCO_VALIDATION must be 1 or 0, got 'maybe'")
vkloco_cli_test(UnknownSubcommand ARGS frobnicate EXPECT_RC nonzero EXPECT_OUTPUT "frobnicate")
vkloco_cli_test(HelpListsSubcommands ARGS --help EXPECT_RC 0 EXPECT_OUTPUT "devices.*selfcheck")

set(calibrations ${PROJECT_SOURCE_DIR}/tests/data/calibrations)
vkloco_cli_test(CalibrationShowsTheDefaultWfovCamera
                ARGS calibration show ${PROJECT_SOURCE_DIR}/assets/calibrations/azure_kinect_wfov_2x2binned.json
                EXPECT_RC 0 EXPECT_OUTPUT "depth brown_conrady 512x512.*valid pixels 78\\.[0-9] %")
vkloco_cli_test(CalibrationImportsAzureKinectJson
                ARGS calibration import --azure ${calibrations}/azure_kinect_sdk_test_unit.json
                     --mode wfov-2x2-binned --out ${CMAKE_CURRENT_BINARY_DIR}/imported_calibration.json
                EXPECT_RC 0 EXPECT_OUTPUT "512x512 fx 252.324 fy 252.379 cx 256.619 cy 256.419")
vkloco_cli_test(CalibrationImportRejectsAnUnknownMode
                ARGS calibration import --azure ${calibrations}/azure_kinect_sdk_test_unit.json
                     --mode wfov --out ${CMAKE_CURRENT_BINARY_DIR}/never_written.json
                EXPECT_RC 1 EXPECT_OUTPUT "unknown depth mode \"wfov\", expected one of: .*wfov-2x2-binned")
vkloco_cli_test(CalibrationMissingFile ARGS calibration show /nonexistent/calibration.json
                EXPECT_RC 1 EXPECT_OUTPUT "/nonexistent/calibration.json: no such file")
vkloco_cli_test(CalibrationNegativeFocalLength ARGS calibration show ${calibrations}/invalid/fx_negative.json
                EXPECT_RC 1 EXPECT_OUTPUT "fx_negative.json: depth.fx must be > 0, got -3.2")
vkloco_cli_test(CalibrationMalformedJson ARGS calibration show ${calibrations}/invalid/malformed_missing_comma.json
                EXPECT_RC 1 EXPECT_OUTPUT "malformed JSON.*line 9")
vkloco_cli_test(CalibrationZeroRadius ARGS calibration show ${calibrations}/invalid/metric_radius_zero.json
                EXPECT_RC 1 EXPECT_OUTPUT "depth.metric_radius must be > 0.0001")
vkloco_cli_test(CalibrationWrongParameterCount ARGS calibration show ${calibrations}/invalid/k_has_five_numbers.json
                EXPECT_RC 1 EXPECT_OUTPUT "depth.k must have 6 numbers, got 5")
vkloco_cli_test(CalibrationNotANumber ARGS calibration show ${calibrations}/invalid/fy_is_null.json
                EXPECT_RC 1 EXPECT_OUTPUT "depth.fy must be a number, got null")
vkloco_cli_test(CalibrationShowPointsAzureFilesToImport
                ARGS calibration show ${calibrations}/azure_kinect_sdk_test_unit.json
                EXPECT_RC 1 EXPECT_OUTPUT "Azure Kinect calibration JSON.*vkloco calibration import")

# vkloco synth: small frame counts keep these to a few seconds each.
set(synth_out ${CMAKE_CURRENT_BINARY_DIR}/synth)
vkloco_cli_test(SynthWritesASequenceFolder
                ARGS synth --scenario unwinder-orbit --frames 3 --out ${synth_out}/orbit --overwrite
                EXPECT_RC 0 EXPECT_OUTPUT "synth unwinder-orbit: 3 frames in [0-9.]+ s \\([0-9.]+ frames/s\\), [0-9.]+ MB.*synth: 3/3 frames")
vkloco_cli_test(SynthJsonSummary
                ARGS --json synth --scenario bobbin-robot --frames 2 --out ${synth_out}/robot --overwrite --depth-only
                EXPECT_RC 0 EXPECT_OUTPUT "\"fps\": [0-9.]+.*\"frames\": 2")
# Both objects of the insertion have ground truth: the bobbin and the unwinder it rolls into.
add_test(NAME cli.SynthInsertionHasBothObjects
         COMMAND sh -c "VKLOCO_VALIDATION=1 LP_NUM_THREADS=2 $<TARGET_FILE:vkloco> synth --scenario bobbin-insertion --frames 2 --depth-only --out ${synth_out}/insertion --overwrite && grep -q ' bobbin ' ${synth_out}/insertion/objects.txt && grep -q ' unwinder ' ${synth_out}/insertion/objects.txt")
vkloco_cli_test(SynthUnknownScenario ARGS synth --scenario moon-walk --frames 2 --out ${synth_out}/never
                EXPECT_RC 1 EXPECT_OUTPUT "error: unknown scenario \"moon-walk\", expected one of: lab-walk, bobbin-handheld")
vkloco_cli_test(SynthBadFrameCount ARGS synth --scenario lab-walk --frames 0 --out ${synth_out}/never
                EXPECT_RC 1 EXPECT_OUTPUT "error: --frames must be at least 1, got 0")
vkloco_cli_test(SynthFrameCountNotANumber ARGS synth --scenario lab-walk --frames many --out ${synth_out}/never
                EXPECT_RC nonzero EXPECT_OUTPUT "--frames")
vkloco_cli_test(SynthBadCalibration
                ARGS synth --scenario lab-walk --frames 1 --out ${synth_out}/never
                     --calibration ${PROJECT_SOURCE_DIR}/tests/data/calibrations/invalid/fx_negative.json
                EXPECT_RC 1 EXPECT_OUTPUT "fx_negative.json: depth.fx must be > 0, got -3.2")
vkloco_cli_test(SynthUnwritableOutput ARGS synth --scenario lab-walk --frames 1 --out /proc/vkloco_synth
                EXPECT_RC 1 EXPECT_OUTPUT "/proc/vkloco_synth: cannot create the output folder")
vkloco_cli_test(SynthRefusesANonEmptyFolder
                ARGS synth --scenario lab-walk --frames 1 --out ${PROJECT_SOURCE_DIR}/tests/data
                EXPECT_RC 1 EXPECT_OUTPUT "tests/data: the output folder is not empty; choose another --out or pass --overwrite")
# The CPU ray-cast depth source, the noise-free sensor and the pinhole calibration.
set(pinhole ${PROJECT_SOURCE_DIR}/assets/calibrations/pinhole_640x480.json)
vkloco_cli_test(SynthRayCastBlocksThroughThePinhole
                ARGS synth --calibration ${pinhole} --scenario blocks-approach --depth-source raycast --frames 2
                     --out ${synth_out}/blocks_raycast --overwrite
                EXPECT_RC 0 EXPECT_OUTPUT "synth blocks-approach: 2 frames .*depth by CPU ray-cast, noisy")
# Every sequence has its IMU: 3 frames (0 .. 2/30 s) give 15 samples at 200 Hz, and
# calibration.json places the IMU, also where the --calibration (the pinhole's) has none.
add_test(NAME cli.SynthWritesTheImuAndItsPose
         COMMAND sh -c "$<TARGET_FILE:vkloco> synth --calibration ${pinhole} --scenario lab-turn --frames 3 --depth-only --out ${synth_out}/imu --overwrite | grep -q '15 IMU samples at 200 Hz' && test $(grep -vc '^#' ${synth_out}/imu/imu.txt) -eq 15 && grep -q imu_T_depth ${synth_out}/imu/calibration.json && $<TARGET_FILE:vkloco> calibration show ${synth_out}/imu/calibration.json | grep -q 'IMU 51.2 mm from the depth camera'")
set_tests_properties(cli.SynthWritesTheImuAndItsPose PROPERTIES ENVIRONMENT "VKLOCO_VALIDATION=1;LP_NUM_THREADS=2")
vkloco_cli_test(SynthNoiseFreeRayCastJson
                ARGS --json synth --scenario bobbin-handheld --depth-source raycast --noise-free --depth-scale 0.0001
                     --depth-only --frames 1 --out ${synth_out}/bobbin_noise_free --overwrite
                EXPECT_RC 0 EXPECT_OUTPUT "\"depth_scale\": 0.0001,.*\"depth_source\": \"raycast\".*\"noise_free\": true")
vkloco_cli_test(SynthUnknownDepthSource
                ARGS synth --scenario lab-walk --frames 1 --depth-source gpu --out ${synth_out}/never
                EXPECT_RC 1 EXPECT_OUTPUT "error: --depth-source must be render .* or raycast .*, got 'gpu'")
vkloco_cli_test(SynthNoiseFreeExcludesANoiseLevel
                ARGS synth --scenario lab-walk --frames 1 --noise-free --noise-at-1m-mm 2 --out ${synth_out}/never
                EXPECT_RC nonzero EXPECT_OUTPUT "--noise-at-1m-mm excludes --noise-free")
vkloco_cli_test(SynthBadDepthScale
                ARGS synth --scenario lab-walk --frames 1 --depth-scale -0.001 --out ${synth_out}/never
                EXPECT_RC 1 EXPECT_OUTPUT "error: --depth-scale must be > 0 metres per unit, got -0.001")
add_test(NAME cli.SynthNoiseFreeFramesIgnoreTheSeed
         COMMAND sh -c "for seed in 1 2; do $<TARGET_FILE:vkloco> synth --scenario blocks-approach --frames 1 --depth-only --depth-source raycast --noise-free --seed $seed --out ${synth_out}/noise_free_$seed --overwrite || exit 1; done; diff -r ${synth_out}/noise_free_1/depth ${synth_out}/noise_free_2/depth")
set_tests_properties(cli.SynthNoiseFreeFramesIgnoreTheSeed PROPERTIES ENVIRONMENT "VKLOCO_VALIDATION=1;LP_NUM_THREADS=2")
add_test(NAME cli.SynthSameSeedSameFiles
         COMMAND sh -c "for run in a b; do $<TARGET_FILE:vkloco> synth --scenario bobbin-handheld --frames 2 --seed 5 --out ${synth_out}/seed_$run --overwrite || exit 1; done; diff -r ${synth_out}/seed_a ${synth_out}/seed_b")
set_tests_properties(cli.SynthSameSeedSameFiles PROPERTIES ENVIRONMENT "VKLOCO_VALIDATION=1;LP_NUM_THREADS=2")

# vkloco view: one 3-frame bobbin sequence, made once (a fixture), with the bobbin's ground
# truth rewritten as a tracker's trajectory and as one of another sequence (timestamps
# 100 s later).
set(view_out ${CMAKE_CURRENT_BINARY_DIR}/view)
set(view_seq ${view_out}/sequence)
add_test(NAME cli.ViewMakesItsSequence
         COMMAND sh -c "$<TARGET_FILE:vkloco> synth --scenario bobbin-handheld --frames 3 --out ${view_seq} --overwrite && mkdir -p ${view_out}/tracked ${view_out}/shifted && awk '$2 == \"bobbin\" { print $1, $3, $4, $5, $6, $7, $8, $9 }' ${view_seq}/objects.txt > ${view_out}/tracked/bobbin.txt && awk '$2 == \"bobbin\" { print $1 + 100, $3, $4, $5, $6, $7, $8, $9 }' ${view_seq}/objects.txt > ${view_out}/shifted/bobbin.txt")
set_tests_properties(cli.ViewMakesItsSequence PROPERTIES FIXTURES_SETUP view_sequence
                     ENVIRONMENT "VKLOCO_VALIDATION=1;LP_NUM_THREADS=2")
vkloco_cli_test(ViewScreenshotOfGroundTruth
                ARGS view --sequence ${view_seq} --screenshot ${view_out}/ground_truth.png
                EXPECT_RC 0 EXPECT_OUTPUT "view: wrote .*ground_truth.png \\(1430x568\\): frame 0/3  t 0.000 s  ground truth: bobbin 1\\.[0-9][0-9] m")
vkloco_cli_test(ViewScreenshotOfTrackedTrajectoryAsJson
                ARGS --json view --sequence ${view_seq} --trajectory ${view_out}/tracked/bobbin.txt --frame 2
                     --screenshot ${view_out}/tracked.png
                EXPECT_RC 0 EXPECT_OUTPUT "\"has_pose\": true.*\"name\": \"bobbin\".*\"source\": \"tracked\"")
add_test(NAME cli.ViewScreenshotIsAPng
         COMMAND sh -c "rm -f ${view_out}/check.png && $<TARGET_FILE:vkloco> view --sequence ${view_seq} --frame 1 --screenshot ${view_out}/check.png >/dev/null && head -c 8 ${view_out}/check.png | od -An -c | grep -q 'P   N   G'")
set_tests_properties(cli.ViewScreenshotIsAPng PROPERTIES ENVIRONMENT "VKLOCO_VALIDATION=1;LP_NUM_THREADS=2")
vkloco_cli_test(ViewWithoutDisplayOrScreenshot ARGS view --sequence ${view_seq} ENV "DISPLAY=;WAYLAND_DISPLAY="
                EXPECT_RC 1 EXPECT_OUTPUT "error: no display: set DISPLAY or use --screenshot FILE")
vkloco_cli_test(ViewMissingSequence ARGS view --sequence /nonexistent/sequence --screenshot ${view_out}/never.png
                EXPECT_RC 1 EXPECT_OUTPUT "error: /nonexistent/sequence: no such sequence folder")
vkloco_cli_test(ViewMissingModel
                ARGS view --sequence ${view_seq} --models ${PROJECT_SOURCE_DIR}/tests/data --screenshot ${view_out}/never.png
                EXPECT_RC 1 EXPECT_OUTPUT "tests/data: no model for object 'bobbin' \\(looked for bobbin.glb")
vkloco_cli_test(ViewBadTrajectory
                ARGS view --sequence ${view_seq} --trajectory ${view_seq}/depth.txt --screenshot ${view_out}/never.png
                EXPECT_RC 1 EXPECT_OUTPUT "depth.txt:[0-9]+: expected 8 fields 'timestamp tx ty tz qx qy qz qw', got 2")
vkloco_cli_test(ViewTrajectoryOfAnotherSequence
                ARGS view --sequence ${view_seq} --trajectory ${view_out}/shifted/bobbin.txt --screenshot ${view_out}/never.png
                EXPECT_RC 1 EXPECT_OUTPUT "shifted/bobbin.txt: none of its 3 timestamps is a depth timestamp of")
vkloco_cli_test(ViewFrameOutOfRange ARGS view --sequence ${view_seq} --frame 3 --screenshot ${view_out}/never.png
                EXPECT_RC 1 EXPECT_OUTPUT "error: --frame 3 is out of range: .*sequence has 3 frames \\(0 to 2\\)")
vkloco_cli_test(ViewHelpDocumentsTestOptions ARGS view --help EXPECT_RC 0
                EXPECT_OUTPUT "--screenshot.*--quit-after-s.*automated tests.*space play/pause")
set_tests_properties(cli.ViewScreenshotOfGroundTruth cli.ViewScreenshotOfTrackedTrajectoryAsJson
                     cli.ViewScreenshotIsAPng cli.ViewWithoutDisplayOrScreenshot cli.ViewMissingModel
                     cli.ViewBadTrajectory cli.ViewTrajectoryOfAnotherSequence cli.ViewFrameOutOfRange
                     PROPERTIES FIXTURES_REQUIRED view_sequence)
# The real window, on a virtual X server where there is one: plays the 3 frames at 30 Hz
# and closes itself after 2 s.
find_program(XVFB_RUN xvfb-run)
if(XVFB_RUN)
  add_test(NAME cli.ViewWindowUnderXvfb
           COMMAND ${CMAKE_COMMAND}
                   "-DCOMMAND=${XVFB_RUN};-a;$<TARGET_FILE:vkloco>;view;--sequence;${view_seq};--play;--quit-after-s;2"
                   -DEXPECT_RC=0 "-DEXPECT_OUTPUT=view: window closed on frame 2 of 3 after showing 3 frames"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
  set_tests_properties(cli.ViewWindowUnderXvfb PROPERTIES FIXTURES_REQUIRED view_sequence
                       ENVIRONMENT "VKLOCO_VALIDATION=1;LP_NUM_THREADS=2")
endif()

# vkloco track on a short synthetic sequence with hands occluding the bobbin.
set(track_seq ${CMAKE_CURRENT_BINARY_DIR}/track_sequence)
set(track_out ${CMAKE_CURRENT_BINARY_DIR}/track_output)
set(bobbin ${PROJECT_SOURCE_DIR}/assets/models/bobbin.glb)
add_test(NAME cli.TrackSequenceSetup
         COMMAND ${CMAKE_COMMAND} -E env VKLOCO_VALIDATION=1 LP_NUM_THREADS=2
                 $<TARGET_FILE:vkloco> synth --scenario bobbin-handheld --frames 12 --depth-only
                 --out ${track_seq} --overwrite)
set_tests_properties(cli.TrackSequenceSetup PROPERTIES FIXTURES_SETUP track_sequence)
vkloco_cli_test(TrackFromGroundTruthWritesTrajectoryAndSummary
                ARGS track --sequence ${track_seq} --model ${bobbin} --init-from-groundtruth
                     --out ${track_out}/gt --overwrite --overlays --json
                EXPECT_RC 0
                EXPECT_OUTPUT "tracked 12 frames.*0 with an object lost.*bobbin +lost 0, degraded 0 frames; vs ground truth: RMSE [0-2]\\.[0-9]+ mm.*\"degraded_frames\":0,\"lost_frames\":0")
vkloco_cli_test(TrackInOneSubmission
                ARGS track --sequence ${track_seq} --model ${bobbin} --init-from-groundtruth
                     --out ${track_out}/one --overwrite --submission one
                EXPECT_RC 0
                EXPECT_OUTPUT "tracked 12 frames.*0 with an object lost.*bobbin +lost 0, degraded 0 frames; vs ground truth: RMSE [0-2]\\.[0-9]+ mm")
vkloco_cli_test(TrackUnknownSubmission
                ARGS track --sequence ${track_seq} --model ${bobbin} --init-from-groundtruth
                     --out ${track_out}/all --overwrite --submission all
                EXPECT_RC nonzero EXPECT_OUTPUT "--submission: all not in")
vkloco_cli_test(TrackNeedsAnInitialPose ARGS track --sequence ${track_seq} --model ${bobbin} --out ${track_out}/none
                EXPECT_RC 1 EXPECT_OUTPUT "give either --init POSEFILE \\(one per --model\\) or --init-from-groundtruth")
vkloco_cli_test(TrackInitCountMustMatchModels
                ARGS track --sequence ${track_seq} --model ${bobbin} --model ${bobbin} --init ${track_seq}/x --out ${track_out}/n
                EXPECT_RC 1 EXPECT_OUTPUT "--init must be given once per --model: 2 models, 1 initial poses")
vkloco_cli_test(TrackMissingModel ARGS track --sequence ${track_seq} --model /nonexistent/bobbin.glb --init-from-groundtruth
                     --out ${track_out}/missing
                EXPECT_RC 1 EXPECT_OUTPUT "/nonexistent/bobbin.glb: no such model file")
vkloco_cli_test(TrackMissingSequence ARGS track --sequence /nonexistent/seq --model ${bobbin} --init-from-groundtruth
                     --out ${track_out}/missing
                EXPECT_RC 1 EXPECT_OUTPUT "/nonexistent/seq")
vkloco_cli_test(TrackModelNotInGroundTruth
                ARGS track --sequence ${track_seq} --model ${PROJECT_SOURCE_DIR}/assets/models/unwinder.glb
                     --init-from-groundtruth --out ${track_out}/unwinder --overwrite
                EXPECT_RC 1 EXPECT_OUTPUT "objects.txt: no pose of 'unwinder' at the first depth frame")
vkloco_cli_test(TrackBadPoseFile
                ARGS track --sequence ${track_seq} --model ${bobbin} --init ${track_seq}/depth.txt
                     --out ${track_out}/badpose --overwrite
                EXPECT_RC 1 EXPECT_OUTPUT "depth.txt")
vkloco_cli_test(TrackRobustScaleMustBeAutoOrPositive
                ARGS track --sequence ${track_seq} --model ${bobbin} --init-from-groundtruth
                     --out ${track_out}/badscale --overwrite --robust-scale -0.001
                EXPECT_RC 1 EXPECT_OUTPUT "--robust-scale must be auto or a number of metres > 0, got '-0.001'")
vkloco_cli_test(TrackRobustScaleNotANumber
                ARGS track --sequence ${track_seq} --model ${bobbin} --init-from-groundtruth
                     --out ${track_out}/badscale --overwrite --robust-scale 1mm
                EXPECT_RC 1 EXPECT_OUTPUT "--robust-scale must be auto or a number of metres > 0, got '1mm'")
vkloco_cli_test(TrackUnknownRobustKernel
                ARGS track --sequence ${track_seq} --model ${bobbin} --init-from-groundtruth
                     --out ${track_out}/badkernel --overwrite --robust cauchy
                EXPECT_RC 1 EXPECT_OUTPUT "--robust must be none, huber or tukey, got 'cauchy'")
vkloco_cli_test(TrackNegativeSensorNoise
                ARGS track --sequence ${track_seq} --model ${bobbin} --init-from-groundtruth
                     --out ${track_out}/badnoise --overwrite --noise-at-1m-mm -1
                EXPECT_RC nonzero EXPECT_OUTPUT "--noise-at-1m-mm: Value -1 not in range")
# The fixed scale is the one every frame's final step used: robust_scale_mm (column 12).
add_test(NAME cli.TrackFixedRobustScaleIsReported
         COMMAND sh -c "VKLOCO_VALIDATION=1 LP_NUM_THREADS=2 $<TARGET_FILE:vkloco> track --sequence ${track_seq} --model ${bobbin} --init-from-groundtruth --out ${track_out}/fixedscale --overwrite --robust huber --robust-scale 0.004 && awk -F, 'NR > 1 && $12 != \"4.0000\" { bad = 1 } END { exit bad || NR != 13 }' ${track_out}/fixedscale/quality.csv")
set_tests_properties(cli.TrackRobustScaleMustBeAutoOrPositive cli.TrackRobustScaleNotANumber
                     cli.TrackUnknownRobustKernel cli.TrackFixedRobustScaleIsReported cli.TrackNegativeSensorNoise
                     PROPERTIES FIXTURES_REQUIRED track_sequence)
set_tests_properties(cli.TrackFromGroundTruthWritesTrajectoryAndSummary cli.TrackInOneSubmission
                     cli.TrackUnknownSubmission cli.TrackNeedsAnInitialPose
                     cli.TrackInitCountMustMatchModels cli.TrackModelNotInGroundTruth cli.TrackBadPoseFile
                     cli.TrackMissingModel
                     PROPERTIES FIXTURES_REQUIRED track_sequence)

# vkloco bench track: its help says what each peer is; a run of the fewest frames ends with
# the JSON line, accuracy of both same-problem trackers in it (or that ViSP is not built in).
vkloco_cli_test(BenchTrackHelpNamesItsPeers ARGS bench track --help EXPECT_RC 0
                EXPECT_OUTPUT "ICPOdometry is whole-frame odometry.*ViSP's dense depth model-based tracker")
vkloco_cli_test(BenchTrackNeedsEightFrames ARGS bench track --frames 2 EXPECT_RC 1
                EXPECT_OUTPUT "error: --frames must be at least 8, got 2")
if(VISP_FOUND)
  set(bench_visp_output "\"rmse_t_m\":[0-9.e-]+.*\"visp_built_in\":true.*\"visp_rmse_t_m\":[0-9.e-]+")
else()
  set(bench_visp_output "\"rmse_t_m\":[0-9.e-]+.*\"visp_built_in\":false")
endif()
vkloco_cli_test(BenchTrackShortRun ARGS bench track --frames 8 EXPECT_RC 0 EXPECT_OUTPUT "${bench_visp_output}")

# vkloco eval: a unit square and the same square turned and shifted (tests/data/trajectories).
set(trajectories ${PROJECT_SOURCE_DIR}/tests/data/trajectories)
vkloco_cli_test(EvalAteOfARigidlyMovedSquareIsZero
                ARGS eval ate ${trajectories}/square_ref.txt ${trajectories}/square_est.txt
                EXPECT_RC 0 EXPECT_OUTPUT "4 associated poses \\(within 0.02 s\\), rigidly aligned.*rmse 0.000000 ")
vkloco_cli_test(EvalAteWithoutAlignmentSeesTheShift
                ARGS eval ate --no-align ${trajectories}/square_ref.txt ${trajectories}/square_est.txt
                EXPECT_RC 0 EXPECT_OUTPUT "not aligned.*rmse [1-9]")
vkloco_cli_test(EvalAteJson
                ARGS --json eval ate ${trajectories}/square_ref.txt ${trajectories}/square_est.txt
                EXPECT_RC 0 EXPECT_OUTPUT "\"ate_rmse_m\": [0-9.e-]+,.*\"metric\": \"ate\",.*\"pairs\": 4,")
vkloco_cli_test(EvalRpeJson
                ARGS eval rpe ${trajectories}/square_ref.txt ${trajectories}/square_est.txt --delta 1 --json
                EXPECT_RC 0
                EXPECT_OUTPUT "\"delta_s\": 1.0,.*\"pairs\": 2,.*\"rpe_r_rmse_deg\": [0-9.e-]+,.*\"rpe_r_rmse_deg_per_s\": [0-9.e-]+,.*\"rpe_t_rmse_m\": [0-9.e-]+,.*\"rpe_t_rmse_m_per_s\": [0-9.e-]+")
vkloco_cli_test(EvalRpeSummary
                ARGS eval rpe ${trajectories}/square_ref.txt ${trajectories}/square_est.txt
                EXPECT_RC 0 EXPECT_OUTPUT "over 1 s: 2 pose pairs among 4 associated poses.*translation per second .* m/s")
vkloco_cli_test(EvalMissingFile ARGS eval ate /nonexistent/ref.txt ${trajectories}/square_est.txt
                EXPECT_RC 1 EXPECT_OUTPUT "error: /nonexistent/ref.txt: no such file")
vkloco_cli_test(EvalMalformedLineNamesFileAndLine
                ARGS eval rpe ${trajectories}/square_ref.txt ${trajectories}/invalid/seven_fields.txt
                EXPECT_RC 1
                EXPECT_OUTPUT "error: .*invalid/seven_fields.txt:3: expected 8 fields 'timestamp tx ty tz qx qy qz qw', got 7")
vkloco_cli_test(EvalZeroQuaternion
                ARGS eval ate ${trajectories}/invalid/zero_quaternion.txt ${trajectories}/square_est.txt
                EXPECT_RC 1 EXPECT_OUTPUT "zero_quaternion.txt:3: the quaternion qx qy qz qw must have unit length, got length 0")
vkloco_cli_test(EvalAteNeedsThreeAssociatedPoses
                ARGS eval ate ${trajectories}/square_ref.txt ${trajectories}/far_stamps.txt
                EXPECT_RC 1
                EXPECT_OUTPUT "error: EST [^ ]*far_stamps.txt against REF [^ ]*square_ref.txt: the absolute trajectory error needs at least 3 associated poses to align the trajectories, got 0")
vkloco_cli_test(EvalRpeNeedsAPair
                ARGS eval rpe ${trajectories}/square_ref.txt ${trajectories}/far_stamps.txt
                EXPECT_RC 1 EXPECT_OUTPUT "far_stamps.txt against REF .*: the relative pose error found no pose pair")
vkloco_cli_test(EvalRejectsANonPositiveWindow
                ARGS eval ate --max-difference=0 ${trajectories}/square_ref.txt ${trajectories}/square_est.txt
                EXPECT_RC 1 EXPECT_OUTPUT "error: --max-difference must be > 0 seconds, got 0")
vkloco_cli_test(EvalNeedsAMetric ARGS eval EXPECT_RC nonzero EXPECT_OUTPUT "ate.*rpe|A subcommand is required")
vkloco_cli_test(EvalHelpNamesBothMetrics ARGS eval --help EXPECT_RC 0
                EXPECT_OUTPUT "ate.*Absolute trajectory error.*rpe.*Relative pose error")

# vkloco import redwood: the public ICL-NUIM micro cut (shared/data, outside the repository)
# laid out as a sequence folder once, its first 60 frames, for the SLAM's tests below;
# without the data those tests are not added.
set(icl_data ${VKLOCO_SHARED_DATA_DIR}/icl_livingroom1_micro)
set(icl_seq ${CMAKE_CURRENT_BINARY_DIR}/icl_livingroom1_micro_60)
vkloco_cli_test(ImportRedwoodMissingImages
                ARGS import redwood --images /nonexistent/image --depth /nonexistent/depth --log /nonexistent/x.log
                     --intrinsics /nonexistent/camera.json --out ${CMAKE_CURRENT_BINARY_DIR}/never
                EXPECT_RC 1 EXPECT_OUTPUT "error: --images /nonexistent/image: no such folder")
if(EXISTS ${icl_data}/open3d_trajectory.log)
  set(VKLOCO_ICL_DATA ON)
  set(icl_import import redwood --images ${icl_data}/image --depth ${icl_data}/depth
                 --log ${icl_data}/open3d_trajectory.log --intrinsics ${icl_data}/camera_primesense.json)
  vkloco_cli_test(ImportIclMicro ARGS ${icl_import} --frames 60 --out ${icl_seq} --overwrite
                  EXPECT_RC 0 EXPECT_OUTPUT "imported 60 frames \\(640x480, fx 525.0 fy 525.0 cx 319.5 cy 239.5\\)")
  set_tests_properties(cli.ImportIclMicro PROPERTIES FIXTURES_SETUP icl_sequence)
  # Stamps 1 + i / 30 s; the ground truth is the .log's first 60 poses.
  add_test(NAME cli.ImportedIclIsASequenceFolder
           COMMAND sh -c "grep -q '^1.033333 rgb/' ${icl_seq}/rgb.txt && grep -q '^2.966667 depth/' ${icl_seq}/depth.txt && test $(grep -vc '^#' ${icl_seq}/groundtruth.txt) -eq 60 && grep -q '\"depth_scale\": 0.001' ${icl_seq}/calibration.json")
  set_tests_properties(cli.ImportedIclIsASequenceFolder PROPERTIES FIXTURES_REQUIRED icl_sequence)
  vkloco_cli_test(ImportRedwoodMalformedLog
                  ARGS import redwood --images ${icl_data}/image --depth ${icl_data}/depth
                       --log ${icl_data}/camera_primesense.json --intrinsics ${icl_data}/camera_primesense.json
                       --out ${CMAKE_CURRENT_BINARY_DIR}/never
                  EXPECT_RC 1 EXPECT_OUTPUT "camera_primesense.json:1: expected a header of three integers")
  vkloco_cli_test(ImportRedwoodBadIntrinsics
                  ARGS import redwood --images ${icl_data}/image --depth ${icl_data}/depth
                       --log ${icl_data}/open3d_trajectory.log --intrinsics ${icl_data}/open3d_trajectory.log
                       --out ${CMAKE_CURRENT_BINARY_DIR}/never
                  EXPECT_RC 1 EXPECT_OUTPUT "open3d_trajectory.log: malformed JSON")
else()
  message(STATUS "${icl_data} not found: the CLI tests on ICL-NUIM are skipped")
endif()

# vkloco slam: option errors first (no file is read before they are told).
set(slam_out ${CMAKE_CURRENT_BINARY_DIR}/slam)
vkloco_cli_test(SlamNeedsASequence ARGS slam --out ${slam_out}/never EXPECT_RC nonzero
                EXPECT_OUTPUT "--sequence is required")
vkloco_cli_test(SlamUnknownMode ARGS slam --sequence /nonexistent/seq --mode explore --out ${slam_out}/never
                EXPECT_RC 1 EXPECT_OUTPUT "error: --mode must be mapping, localization or map-localize, got 'explore'")
vkloco_cli_test(SlamLocalizationNeedsAMap
                ARGS slam --sequence /nonexistent/seq --mode localization --out ${slam_out}/never
                EXPECT_RC 1 EXPECT_OUTPUT "error: --mode localization needs --map FILE")
vkloco_cli_test(SlamMapLocalizeNeedsAMap
                ARGS slam --sequence /nonexistent/seq --mode map-localize --out ${slam_out}/never
                EXPECT_RC 1 EXPECT_OUTPUT "error: --mode map-localize needs --map FILE")
vkloco_cli_test(SlamMappingRefusesAPriorMap
                ARGS slam --sequence /nonexistent/seq --map /nonexistent/map.db --out ${slam_out}/never
                EXPECT_RC 1 EXPECT_OUTPUT "error: --map is the prior map of --mode localization or map-localize")
vkloco_cli_test(SlamMissingMapFile
                ARGS slam --sequence /nonexistent/seq --mode localization --map /nonexistent/map.db --out ${slam_out}/never
                EXPECT_RC 1 EXPECT_OUTPUT "error: /nonexistent/map.db: no such map file")
vkloco_cli_test(SlamMaskModelsAndTrajectoriesPairUp
                ARGS slam --sequence /nonexistent/seq --mask-models ${bobbin} ${bobbin} --mask-trajectories x.txt
                     --out ${slam_out}/never
                EXPECT_RC 1
                EXPECT_OUTPUT "error: --mask-models and --mask-trajectories pair by order: got 2 models and 1 trajectories")
vkloco_cli_test(SlamMissingSequence ARGS slam --sequence /nonexistent/seq --out ${slam_out}/never
                EXPECT_RC 1 EXPECT_OUTPUT "error: /nonexistent/seq: no such sequence folder")
vkloco_cli_test(SlamDepthOnlySequence ARGS slam --sequence ${track_seq} --out ${slam_out}/never
                EXPECT_RC 1 EXPECT_OUTPUT "track_sequence: a depth-only sequence \\(no rgb.txt\\); the SLAM detects its features in colour")
set_tests_properties(cli.SlamDepthOnlySequence PROPERTIES FIXTURES_REQUIRED track_sequence)
vkloco_cli_test(SlamPlainTumNeedsACalibration ARGS slam --sequence ${PROJECT_SOURCE_DIR}/tests/data/sequences/tum_plain
                     --out ${slam_out}/never
                EXPECT_RC 1 EXPECT_OUTPUT "no calibration.json; a plain TUM dataset needs its camera calibration")
vkloco_cli_test(BenchSlamHelpNamesItsPeer ARGS bench slam --help EXPECT_RC 0
                EXPECT_OUTPUT "cv::rgbd::RgbdICPOdometry.*one JSON line")
# Masks on the 3-frame bobbin sequence of the view tests (the synthetic Kinect: rectified
# into the colour pinhole): the bobbin's own ground truth masks all 3 frames; the same
# trajectory 100 s later masks none, and the summary says so.
vkloco_cli_test(SlamMasksTheBobbin
                ARGS --json slam --sequence ${view_seq} --mask-models ${bobbin}
                     --mask-trajectories ${view_out}/tracked/bobbin.txt --out ${slam_out}/masked --overwrite
                EXPECT_RC 0 EXPECT_OUTPUT "\"masks\":\\[{\"masked_frames\":3,\"masked_pixels\":[1-9][0-9]*,\"name\":\"bobbin\",\"unposed_frames\":0}\\].*\"registration\":\"rectified\"")
vkloco_cli_test(SlamMaskWithoutPosesMasksNothing
                ARGS --json slam --sequence ${view_seq} --mask-models ${bobbin}
                     --mask-trajectories ${view_out}/shifted/bobbin.txt --out ${slam_out}/unposed --overwrite
                EXPECT_RC 0 EXPECT_OUTPUT "\"masked_frames\":0,\"masked_pixels\":0,\"name\":\"bobbin\",\"unposed_frames\":3")
set_tests_properties(cli.SlamMasksTheBobbin cli.SlamMaskWithoutPosesMasksNothing PROPERTIES FIXTURES_REQUIRED view_sequence)
# The soak's Vulkan object leak check (issue 12, item 6; tools/reliability/soak.sh runs its
# 30,000 frames): the 3-frame bobbin sequence played back and forth for 50 frames, tracked
# and localized in the map of its frames under the validation layer, whose object
# lifetime tracking reports every object still alive when the device is destroyed; any
# message fails it. Memory flatness is the long run's: 50 frames are all warm-up.
add_test(NAME reliability.SoakUnderValidation
         COMMAND vkloco-soak --sequence ${view_seq} --model ${bobbin} --frames 50 --sample-every 10 --warmup 10
                 --max-growth-percent 100 --validation --out ${CMAKE_CURRENT_BINARY_DIR}/soak)
set_tests_properties(reliability.SoakUnderValidation PROPERTIES LABELS reliability FIXTURES_REQUIRED view_sequence
                     ENVIRONMENT "VKLOCO_VALIDATION=1;LP_NUM_THREADS=2" TIMEOUT 60)

# vkloco slam on a synthetic Kinect walk through the lab (rectified into the colour
# pinhole), depth ray-cast on the CPU from the models as in their files: every frame
# tracked and the ATE under 2 cm (measured 0.64 cm). The depth is ray-cast, so that the
# SLAM is scored on frames the GPU renderer did not draw.
add_test(NAME cli.SynthLabWalkForSlam
         COMMAND sh -c "VKLOCO_VALIDATION=1 LP_NUM_THREADS=2 $<TARGET_FILE:vkloco> synth --scenario lab-walk --frames 60 --depth-source raycast --out ${slam_out}/lab_walk --overwrite >/dev/null")
set_tests_properties(cli.SynthLabWalkForSlam PROPERTIES FIXTURES_SETUP slam_lab_walk)
vkloco_cli_test(SlamMapsTheSyntheticLabWithinTwoCentimetres
                ARGS slam --sequence ${slam_out}/lab_walk --deterministic --out ${slam_out}/lab_walk_map --overwrite
                EXPECT_RC 0 EXPECT_OUTPUT "60 frames of .*, 60 tracked, 0 lost, .*ATE 0[.]0[01][0-9]* m")
set_tests_properties(cli.SlamMapsTheSyntheticLabWithinTwoCentimetres PROPERTIES FIXTURES_REQUIRED slam_lab_walk)

# The paper's scene (Sec. VI-B): the lab mapped by walking the route beforehand
# (robot-route), then a humanoid rolls the bobbin along it (bobbin-robot, the bobbin about
# a tenth of the depth image, the arms in view) while the SLAM localizes in that map and
# maps what is new (map-localize), with the bobbin masked from vkloco track's poses, and
# without. 150 frames, 2026-12-16: map 0.28 cm; map-localize masked 0.41 cm (97 temporary
# keyframes: thin tracking), largest frame-to-frame error 2.4 cm; unmasked 0.49 cm and 2.2 cm.
# The paper's unmasked failure does not happen here: the bobbin's features are a minority
# that the robust pose refinement rejects. The prior map stays byte for byte as it was.
add_test(NAME cli.SynthRobotRouteForSlam
         COMMAND sh -c "$<TARGET_FILE:vkloco> synth --scenario robot-route --frames 150 --out ${slam_out}/route --overwrite >/dev/null")
add_test(NAME cli.SynthBobbinRobotForSlam
         COMMAND sh -c "$<TARGET_FILE:vkloco> synth --scenario bobbin-robot --frames 150 --out ${slam_out}/bobbin_robot --overwrite >/dev/null")
set_tests_properties(cli.SynthRobotRouteForSlam PROPERTIES FIXTURES_SETUP slam_route_seq
                     ENVIRONMENT "VKLOCO_VALIDATION=1;LP_NUM_THREADS=2")
set_tests_properties(cli.SynthBobbinRobotForSlam PROPERTIES FIXTURES_SETUP slam_bobbin_robot_seq
                     ENVIRONMENT "VKLOCO_VALIDATION=1;LP_NUM_THREADS=2")
vkloco_cli_test(TrackTheRolledBobbinForItsMask
                ARGS track --sequence ${slam_out}/bobbin_robot --model ${bobbin} --init-from-groundtruth
                     --out ${slam_out}/bobbin_robot_track --overwrite
                EXPECT_RC 0 EXPECT_OUTPUT "150 frames")
set_tests_properties(cli.TrackTheRolledBobbinForItsMask PROPERTIES FIXTURES_REQUIRED slam_bobbin_robot_seq
                     FIXTURES_SETUP slam_bobbin_robot_track)
vkloco_cli_test(SlamMapsTheRobotsRoute
                ARGS slam --sequence ${slam_out}/route --deterministic --out ${slam_out}/route_map --overwrite
                EXPECT_RC 0 EXPECT_OUTPUT "150 frames of .*, 150 tracked, 0 lost, .*ATE 0[.]0[01][0-9]* m")
set_tests_properties(cli.SlamMapsTheRobotsRoute PROPERTIES FIXTURES_REQUIRED slam_route_seq FIXTURES_SETUP slam_route_map)
add_test(NAME cli.SlamMapLocalizesWhileTheMaskedBobbinIsRolledInView
         COMMAND sh -c "mkdir -p ${slam_out}/route_prior && cp ${slam_out}/route_map/map.db ${slam_out}/route_prior/map.db && $<TARGET_FILE:vkloco> slam --sequence ${slam_out}/bobbin_robot --mode map-localize --map ${slam_out}/route_prior/map.db --mask-models ${bobbin} --mask-trajectories ${slam_out}/bobbin_robot_track/bobbin.txt --deterministic --out ${slam_out}/bobbin_robot_masked --overwrite | grep -E '150 frames of .*, 150 tracked, 0 lost, .*ATE 0[.]0[01][0-9]* m' && cmp ${slam_out}/route_map/map.db ${slam_out}/route_prior/map.db && $<TARGET_FILE:vkloco> --json eval rpe --delta 0.034 ${slam_out}/bobbin_robot/groundtruth.txt ${slam_out}/bobbin_robot_masked/trajectory.txt | grep -E '\"rpe_t_max_m\": 0[.]0[0-2][0-9]*,'")
vkloco_cli_test(SlamMapLocalizesWhileTheUnmaskedBobbinIsRolledInView
                ARGS slam --sequence ${slam_out}/bobbin_robot --mode map-localize --map ${slam_out}/route_map/map.db
                     --deterministic --out ${slam_out}/bobbin_robot_unmasked --overwrite
                EXPECT_RC 0 EXPECT_OUTPUT "150 frames of .*, 150 tracked, 0 lost, .*ATE [0-9.]+ m")
vkloco_cli_test(SlamLocalizesWhileTheBobbinIsRolledInView
                ARGS slam --sequence ${slam_out}/bobbin_robot --mode localization --map ${slam_out}/route_map/map.db
                     --mask-models ${bobbin} --mask-trajectories ${slam_out}/bobbin_robot_track/bobbin.txt
                     --deterministic --out ${slam_out}/bobbin_robot_localization --overwrite
                EXPECT_RC 0 EXPECT_OUTPUT "150 frames of .*, 150 tracked, 0 lost, .*1 relocalizations.*ATE 0[.]0[01][0-9]* m")
set_tests_properties(cli.SlamMapLocalizesWhileTheMaskedBobbinIsRolledInView
                     cli.SlamMapLocalizesWhileTheUnmaskedBobbinIsRolledInView cli.SlamLocalizesWhileTheBobbinIsRolledInView
                     PROPERTIES FIXTURES_REQUIRED "slam_route_map;slam_bobbin_robot_seq;slam_bobbin_robot_track"
                     ENVIRONMENT "VKLOCO_VALIDATION=1;LP_NUM_THREADS=2")

# A head turning at up to 170 deg/s (lab-turn, 5.7 deg per frame at the centre of each
# swing), seen through TUM fr1's camera (its published plumb-bob intrinsics, depth
# registered to colour, tests/data/calibrations/tum_fr1_registered.json) with a Kinect v1's
# 0.5-4.5 m range and, as a Kinect v1's unsynchronized streams, colour 15 ms after depth:
# every frame tracked and the rotation drift (RPE over 1 s) far under the issue's 1.5 deg/s.
# The trajectory is stamped with the colour's instants, whose poses the features give; with
# the depth's stamps the 15 ms lag alone reads 2.5 deg/s. Measured 2026-12-16: 150/150
# frames, 0.38 deg/s, ATE 1.5 cm (0.45 deg/s and 2.1 cm with each feature's depth read at
# its own pixel, not where the turn had taken it by the depth's instant). With the Azure
# Kinect's 2.88 m range the lab's walls give no depth from there and 77 frames are lost:
# the depth range, not the turn, decides.
add_test(NAME cli.SynthFastTurnThroughTumsCamera
         COMMAND sh -c "$<TARGET_FILE:vkloco> synth --scenario lab-turn --frames 150 --depth-range 0.5 4.5 --color-delay-ms 15 --calibration ${PROJECT_SOURCE_DIR}/tests/data/calibrations/tum_fr1_registered.json --out ${slam_out}/turn --overwrite >/dev/null")
set_tests_properties(cli.SynthFastTurnThroughTumsCamera PROPERTIES FIXTURES_SETUP slam_turn_seq
                     ENVIRONMENT "VKLOCO_VALIDATION=1;LP_NUM_THREADS=2")
add_test(NAME cli.SlamTracksEveryFrameOfAFastTurn
         COMMAND sh -c "$<TARGET_FILE:vkloco> slam --sequence ${slam_out}/turn --deterministic --out ${slam_out}/turn_slam --overwrite | grep -E '150 frames of .*, 150 tracked, 0 lost' && $<TARGET_FILE:vkloco> --json eval rpe ${slam_out}/turn/groundtruth.txt ${slam_out}/turn_slam/trajectory.txt | grep -E '\"rpe_r_rmse_deg_per_s\": (0|1)[.][0-4][0-9]*,'")
set_tests_properties(cli.SlamTracksEveryFrameOfAFastTurn PROPERTIES FIXTURES_REQUIRED slam_turn_seq
                     ENVIRONMENT "VKLOCO_VALIDATION=1;LP_NUM_THREADS=2")
vkloco_cli_test(SynthColourDelayWithinHalfAFrame
                ARGS synth --scenario lab-turn --frames 1 --color-delay-ms 20 --out ${slam_out}/never_turn
                EXPECT_RC 1 EXPECT_OUTPUT "--color-delay-ms must be within [+]-16.7 ms [(]half a frame at 30 Hz[)], got 20")
vkloco_cli_test(SynthColourExposureWithinAFrame
                ARGS synth --scenario lab-turn --frames 1 --color-exposure-ms 40 --out ${slam_out}/never_turn
                EXPECT_RC 1 EXPECT_OUTPUT "--color-exposure-ms must be in [[]0, 33.3[]] ms .*got 40")
vkloco_cli_test(SynthColourTimingNeedsColour
                ARGS synth --scenario lab-turn --frames 1 --depth-only --color-delay-ms 5 --out ${slam_out}/never_turn
                EXPECT_RC 1 EXPECT_OUTPUT "--color-delay-ms and --color-exposure-ms need colour images; drop --depth-only")
vkloco_cli_test(SynthDepthRangeMustBeOrdered
                ARGS synth --scenario lab-turn --frames 1 --depth-range 3 1 --out ${slam_out}/never_turn
                EXPECT_RC 1 EXPECT_OUTPUT "--depth-range must be MIN MAX metres with 0 < MIN < MAX, got 3 1")

# vkloco slam on the first 60 frames of ICL-NUIM: the files and the summary's keys; a second
# --deterministic run writes the same trajectory and map; localization and map-localize
# leave the prior map byte for byte as it was.
if(VKLOCO_ICL_DATA)
  set(icl_out ${slam_out}/icl)
  vkloco_cli_test(SlamMapsIcl ARGS slam --sequence ${icl_seq} --deterministic --out ${icl_out}/a --overwrite
                  EXPECT_RC 0 EXPECT_OUTPUT "slam mapping: 60 frames of .*, [0-9]+ tracked, .*ATE [0-9.]+ m")
  set_tests_properties(cli.SlamMapsIcl PROPERTIES FIXTURES_SETUP icl_map FIXTURES_REQUIRED icl_sequence)
  add_test(NAME cli.SlamIclOutputs COMMAND ${CMAKE_COMMAND} -DOUT=${icl_out}/a -P ${CMAKE_CURRENT_SOURCE_DIR}/check_slam_outputs.cmake)
  add_test(NAME cli.SlamDeterministicRunsWriteIdenticalFiles
           COMMAND sh -c "$<TARGET_FILE:vkloco> slam --sequence ${icl_seq} --deterministic --out ${icl_out}/b --overwrite >/dev/null && cmp ${icl_out}/a/trajectory.txt ${icl_out}/b/trajectory.txt && cmp ${icl_out}/a/map.db ${icl_out}/b/map.db")
  add_test(NAME cli.SlamMapLocalizeLeavesThePriorMapByteIdentical
           COMMAND sh -c "mkdir -p ${icl_out}/prior && cp ${icl_out}/a/map.db ${icl_out}/prior/map.db && $<TARGET_FILE:vkloco> slam --sequence ${icl_seq} --frames 30 --mode map-localize --map ${icl_out}/prior/map.db --deterministic --out ${icl_out}/map_localize --overwrite >/dev/null && cmp ${icl_out}/a/map.db ${icl_out}/prior/map.db && test -f ${icl_out}/map_localize/map.db")
  add_test(NAME cli.SlamLocalizationWritesNoMap
           COMMAND sh -c "mkdir -p ${icl_out}/prior_loc && cp ${icl_out}/a/map.db ${icl_out}/prior_loc/map.db && $<TARGET_FILE:vkloco> slam --sequence ${icl_seq} --frames 30 --mode localization --map ${icl_out}/prior_loc/map.db --deterministic --out ${icl_out}/localization --overwrite >/dev/null && cmp ${icl_out}/a/map.db ${icl_out}/prior_loc/map.db && ${CMAKE_COMMAND} -DOUT=${icl_out}/localization -DEXPECT_MAP=0 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_slam_outputs.cmake")
  # --calibration replaces the folder's calibration.json (as plain TUM datasets need).
  vkloco_cli_test(SlamCalibrationOption
                  ARGS --json slam --sequence ${icl_seq} --calibration ${pinhole} --frames 3 --out ${icl_out}/calibration
                       --overwrite
                  EXPECT_RC 0 EXPECT_OUTPUT "\"fx\":700.0.*\"frames\":3,")
  set_tests_properties(cli.SlamCalibrationOption PROPERTIES FIXTURES_REQUIRED icl_sequence)
  vkloco_cli_test(SlamRefusesToOverwriteThePriorMap
                  ARGS slam --sequence ${icl_seq} --mode localization --map ${icl_out}/a/map.db --out ${icl_out}/a --overwrite
                  EXPECT_RC 1 EXPECT_OUTPUT "a/map.db is the --map file itself")
  set_tests_properties(cli.SlamIclOutputs cli.SlamDeterministicRunsWriteIdenticalFiles
                       cli.SlamMapLocalizeLeavesThePriorMapByteIdentical cli.SlamLocalizationWritesNoMap
                       cli.SlamRefusesToOverwriteThePriorMap
                       PROPERTIES FIXTURES_REQUIRED "icl_sequence;icl_map" ENVIRONMENT "VKLOCO_VALIDATION=1;LP_NUM_THREADS=2")
  vkloco_cli_test(BenchSlamShortRun ARGS bench slam --sequence ${icl_seq} --frames 20 --deterministic
                  EXPECT_RC 0 EXPECT_OUTPUT "\"ate_m\":[0-9.e-]+,.*\"frames\":20,.*\"ms_median\":[0-9.e-]+,.*\"opencv_ate_m\":[0-9.e-]+,.*\"opencv_ms_median\":[0-9.e-]+")
  set_tests_properties(cli.BenchSlamShortRun PROPERTIES FIXTURES_REQUIRED icl_sequence)
endif()

# vkloco map: the enriched map of the synthetic lab (issue 9). The first 18 s of lab-map
# walk past the unwinder's north side, its open end and its south side; the map is built
# from them, the unwinder registered into it (scored against the walk's ground truth kept
# in the map), its waypoints carried over, the map reloaded and shown. lab-map-partial's
# first 11 s glimpse the unwinder from one side: its registration is refused and the map
# left as it was. A map-localize run on the enriched map leaves its enrichment intact.
set(map_out ${CMAKE_CURRENT_BINARY_DIR}/map)
set(unwinder ${PROJECT_SOURCE_DIR}/assets/models/unwinder.glb)
add_test(NAME cli.SynthLabMapWalk
         COMMAND sh -c "$<TARGET_FILE:vkloco> synth --scenario lab-map --frames 540 --out ${map_out}/walk --overwrite >/dev/null")
add_test(NAME cli.SynthLabMapPartialWalk
         COMMAND sh -c "$<TARGET_FILE:vkloco> synth --scenario lab-map-partial --frames 330 --out ${map_out}/partial --overwrite >/dev/null")
set_tests_properties(cli.SynthLabMapWalk PROPERTIES FIXTURES_SETUP map_walk ENVIRONMENT "VKLOCO_VALIDATION=1;LP_NUM_THREADS=2")
set_tests_properties(cli.SynthLabMapPartialWalk PROPERTIES FIXTURES_SETUP map_partial_walk
                     ENVIRONMENT "VKLOCO_VALIDATION=1;LP_NUM_THREADS=2")
add_test(NAME cli.MapBuildsTheLabOnItsFloor
         COMMAND sh -c "$<TARGET_FILE:vkloco> map build --sequence ${map_out}/walk --deterministic --out ${map_out}/lab.db --overwrite | grep -E '540 frames of .*, 540 tracked, .*ATE 0[.]0[01][0-9]* m; cloud [0-9]+ points .*up from the IMU [(]0[.][0-4][0-9]* deg from the floor' && test -s ${map_out}/lab.ply && $<TARGET_FILE:vkloco> --json map show ${map_out}/lab.db | grep -E '\"ground\":[{]\"gravity_angle_rad\":[0-9.e-]+,\"inliers\":[0-9]+,\"normal\":[[](-?[0-9.]+e-[1-9][0-9]|-?0[.]0+),(-?[0-9.]+e-[1-9][0-9]|-?0[.]0+),(1[.]0|0[.]9999)[0-9]*[]]'")
set_tests_properties(cli.MapBuildsTheLabOnItsFloor PROPERTIES FIXTURES_REQUIRED map_walk FIXTURES_SETUP map_lab)
# Measured 2026-12-16 on 540 frames: 5.4 mm and 0.15 deg against the ground truth (16.7 mm
# and 0.75 deg without map build's dense refinement), which include the map's own error.
add_test(NAME cli.MapRegistersTheUnwinderAndCarriesItsWaypoints
         COMMAND sh -c "cp ${map_out}/lab.db ${map_out}/registered.db && $<TARGET_FILE:vkloco> --json map register --map ${map_out}/registered.db --model ${unwinder} --name unwinder | grep -E '\"error_r_deg\":(0|1)[.][0-9e-]+,\"error_t_m\":0[.]0(0|1)[0-9e-]*,.*\"status\":\"registered\"' && $<TARGET_FILE:vkloco> map waypoints --map ${map_out}/registered.db --file ${PROJECT_SOURCE_DIR}/assets/waypoints/unwinder.json | grep -E '3 waypoints of unwinder carried' && $<TARGET_FILE:vkloco> map show ${map_out}/registered.db --png ${map_out}/registered.png > ${map_out}/registered.txt && grep -E 'machines: 1' ${map_out}/registered.txt && grep -E 'unwinder .*fitness 0[.][89]' ${map_out}/registered.txt && grep -E 'waypoints: 3' ${map_out}/registered.txt && grep -E 'unwinder/inserted +insertion .*within 5[.]0 cm / 4[.]4 deg' ${map_out}/registered.txt && test -s ${map_out}/registered.png")
set_tests_properties(cli.MapRegistersTheUnwinderAndCarriesItsWaypoints PROPERTIES FIXTURES_REQUIRED map_lab
                     FIXTURES_SETUP map_registered)
add_test(NAME cli.MapLocalizeKeepsTheEnrichment
         COMMAND sh -c "cp ${map_out}/registered.db ${map_out}/prior.db && $<TARGET_FILE:vkloco> slam --sequence ${map_out}/partial --frames 60 --mode map-localize --map ${map_out}/prior.db --deterministic --out ${map_out}/localize --overwrite >/dev/null && cmp ${map_out}/registered.db ${map_out}/prior.db && $<TARGET_FILE:vkloco> map show ${map_out}/localize/map.db > ${map_out}/localize.txt && grep -E 'machines: 1' ${map_out}/localize.txt && grep -E 'waypoints: 3' ${map_out}/localize.txt")
set_tests_properties(cli.MapLocalizeKeepsTheEnrichment PROPERTIES FIXTURES_REQUIRED "map_registered;map_partial_walk")
add_test(NAME cli.MapRefusesThePartlyMappedUnwinder
         COMMAND sh -c "$<TARGET_FILE:vkloco> map build --sequence ${map_out}/partial --deterministic --out ${map_out}/partial.db --overwrite >/dev/null && cp ${map_out}/partial.db ${map_out}/partial_before.db && ! $<TARGET_FILE:vkloco> map register --map ${map_out}/partial.db --model ${unwinder} --name unwinder 2> ${map_out}/partial_refusal.txt && grep -E 'not registered, (not-found|partly-mapped): .*the map is unchanged' ${map_out}/partial_refusal.txt && cmp ${map_out}/partial.db ${map_out}/partial_before.db")
set_tests_properties(cli.MapRefusesThePartlyMappedUnwinder PROPERTIES FIXTURES_REQUIRED map_partial_walk)
set_tests_properties(cli.MapBuildsTheLabOnItsFloor cli.MapRegistersTheUnwinderAndCarriesItsWaypoints
                     cli.MapLocalizeKeepsTheEnrichment cli.MapRefusesThePartlyMappedUnwinder
                     PROPERTIES ENVIRONMENT "VKLOCO_VALIDATION=1;LP_NUM_THREADS=2")
vkloco_cli_test(MapShowMissingFile ARGS map show /nonexistent/map.db EXPECT_RC 1 EXPECT_OUTPUT "/nonexistent/map.db")
vkloco_cli_test(MapShowNotAMap ARGS map show ${unwinder} EXPECT_RC 1 EXPECT_OUTPUT "unwinder.glb: .*not")
vkloco_cli_test(MapRegisterNeedsADenseCloud
                ARGS map register --map ${PROJECT_SOURCE_DIR}/tests/data/maps/version1.vklm --model ${unwinder} --name unwinder
                EXPECT_RC 1 EXPECT_OUTPUT "has no dense cloud to register a machine to; build the map with `vkloco map build`")
vkloco_cli_test(MapRegisterBadGuess
                ARGS map register --map /nonexistent/map.db --model ${unwinder} --name unwinder --guess 1,2,nan
                EXPECT_RC 1 EXPECT_OUTPUT "--guess takes x,y,yaw")
vkloco_cli_test(MapRegisterBadName
                ARGS map register --map /nonexistent/map.db --model ${unwinder} --name "two words"
                EXPECT_RC 1 EXPECT_OUTPUT "--name must be letters, digits")
vkloco_cli_test(MapWaypointsNeedTheMachine
                ARGS map waypoints --map ${PROJECT_SOURCE_DIR}/tests/data/maps/version1.vklm
                     --file ${PROJECT_SOURCE_DIR}/assets/waypoints/unwinder.json
                EXPECT_RC 1 EXPECT_OUTPUT "no machine \"unwinder\" to carry its waypoints from [(]registered: none[)]")
vkloco_cli_test(MapWaypointsMalformedFile
                ARGS map waypoints --map ${PROJECT_SOURCE_DIR}/tests/data/maps/version1.vklm --file ${unwinder}
                EXPECT_RC 1 EXPECT_OUTPUT "unwinder.glb: not valid JSON")
vkloco_cli_test(MapBuildVoxelOutOfRange
                ARGS map build --sequence /nonexistent/seq --out ${map_out}/never.db --voxel-m 0
                EXPECT_RC 1 EXPECT_OUTPUT "--voxel-m must be within 0.005-0.5 m")
vkloco_cli_test(MapBuildRefusesToReplaceAFile
                ARGS map build --sequence /nonexistent/seq --out ${PROJECT_SOURCE_DIR}/tests/data/maps/version1.vklm
                EXPECT_RC 1 EXPECT_OUTPUT "version1.vklm: the file exists; choose another name or pass --overwrite")
vkloco_cli_test(MapBuildMissingSequence
                ARGS map build --sequence /nonexistent/seq --out ${CMAKE_CURRENT_BINARY_DIR}/never_map.db
                EXPECT_RC 1 EXPECT_OUTPUT "/nonexistent/seq")

# vkloco mission, the README's main job, with the oracle perception (the simulation's truth
# plus noise: seconds here; the real perception's run is the benchmark): the insertion
# mission's bobbin ends in the slot, its report folder holds every file; an estimate lost
# in the middle of a push stops the robot; bad options and files are clear errors.
set(mission_out ${CMAKE_CURRENT_BINARY_DIR}/mission)
vkloco_cli_test(MissionOracleInsertsTheBobbin
                ARGS mission --perception oracle --out ${mission_out}/oracle --overwrite
                EXPECT_RC 0 EXPECT_OUTPUT "mission: INSERTED after .*insertion error: lateral .*collisions 0.*report: ")
set_tests_properties(cli.MissionOracleInsertsTheBobbin PROPERTIES FIXTURES_SETUP mission_oracle)
add_test(NAME cli.MissionReportHoldsEveryFile
         COMMAND sh -c "cd ${mission_out}/oracle && test -s index.html && test -s ticks.csv && test -s top_view.png && test -s distance.svg && test -s facing.svg && test -s align.svg && grep -q '\"inserted\": true' summary.json && grep -q '\"failure\": null' summary.json && grep -q '<svg' index.html")
set_tests_properties(cli.MissionReportHoldsEveryFile PROPERTIES FIXTURES_REQUIRED mission_oracle)
# The page as a browser reads it, with no network: headless Chromium's DOM holds the summary
# table, the three plots and the top view (Debian's chromium; tools/setup.sh installs it).
find_program(CHROMIUM chromium REQUIRED)
add_test(NAME cli.MissionReportOpensInHeadlessChromium
         COMMAND sh -c "${CHROMIUM} --headless --no-sandbox --disable-gpu --no-first-run --user-data-dir=${mission_out}/chromium-profile --dump-dom file://${mission_out}/oracle/index.html 2>/dev/null > ${mission_out}/dom.html && test $(grep -o '<svg' ${mission_out}/dom.html | wc -l) -eq 3 && grep -q '<table id=\"summary\">' ${mission_out}/dom.html && grep -q '<img alt=\"Top view' ${mission_out}/dom.html")
set_tests_properties(cli.MissionReportOpensInHeadlessChromium PROPERTIES FIXTURES_REQUIRED mission_oracle)
vkloco_cli_test(MissionLossMidPushStopsTheRobot
                ARGS mission --perception oracle --inject-loss 20,3 --out ${mission_out}/loss --overwrite
                EXPECT_RC 0 EXPECT_OUTPUT "INSERTED.*stops on a lost estimate [1-9]")
vkloco_cli_test(MissionJsonSummary
                ARGS --json mission --perception oracle --out ${mission_out}/json --overwrite
                EXPECT_RC 0 EXPECT_OUTPUT "\"angle_error_deg\":.*\"inserted\":true")
vkloco_cli_test(MissionRefusesToOverwriteAReport
                ARGS mission --perception oracle --out ${mission_out}/oracle
                EXPECT_RC 1 EXPECT_OUTPUT "a mission report is there; choose another --out or pass --overwrite")
set_tests_properties(cli.MissionRefusesToOverwriteAReport PROPERTIES FIXTURES_REQUIRED mission_oracle)
# Interactive missions: the operator's actions typed on stdin, a line at a time (a bad one
# is named by its line), and the paper's wheelbarrow sequence from its mission file.
add_test(NAME cli.MissionOperatorActionsOnStdin
         COMMAND sh -c "mkdir -p ${mission_out} && printf 'WalkRelative\\nGraspObject\\nStraightObject 0.3\\nReleaseObject\\n' | $<TARGET_FILE:vkloco> mission ${PROJECT_SOURCE_DIR}/tests/data/control/mission_operator_stdin.json --perception oracle --out ${mission_out}/stdin --overwrite > ${mission_out}/stdin.txt 2>&1 && grep -q 'mission: COMPLETED' ${mission_out}/stdin.txt && grep -q '\"completed\": true' ${mission_out}/stdin/summary.json && grep -q '\"inserted\": null' ${mission_out}/stdin/summary.json")
add_test(NAME cli.MissionOperatorBadLineOnStdin
         COMMAND sh -c "mkdir -p ${mission_out} && printf 'WalkRelative\\nJump 2\\n' | $<TARGET_FILE:vkloco> mission ${PROJECT_SOURCE_DIR}/tests/data/control/mission_operator_stdin.json --perception oracle --out ${mission_out}/stdin-bad --overwrite > ${mission_out}/stdin-bad.txt 2>&1; test $? -eq 1 && grep -q 'stdin:2: unknown action' ${mission_out}/stdin-bad.txt")
vkloco_cli_test(MissionWheelbarrowCompletes
                ARGS mission ${PROJECT_SOURCE_DIR}/assets/missions/wheelbarrow.json --perception oracle
                     --out ${mission_out}/wheelbarrow --overwrite
                EXPECT_RC 0 EXPECT_OUTPUT "mission: COMPLETED.*the object moved \\+1\\.[0-9]+ m forward")
vkloco_cli_test(MissionBadInjectedLoss ARGS mission --perception oracle --inject-loss 5,-1 --out ${mission_out}/never
                EXPECT_RC 1 EXPECT_OUTPUT "--inject-loss takes START,DURATION")
vkloco_cli_test(MissionInjectedDeviceLossNeedsTheRealPerception
                ARGS mission --perception oracle --inject-device-lost 10 --out ${mission_out}/never
                EXPECT_RC 1 EXPECT_OUTPUT "--inject-device-lost loses the perception's GPU device, which only the real")
vkloco_cli_test(MissionBadInjectedDeviceLoss ARGS mission --inject-device-lost -2 --out ${mission_out}/never
                EXPECT_RC 1 EXPECT_OUTPUT "--inject-device-lost takes a simulated time in seconds >= 0")
vkloco_cli_test(MissionUnknownPerception ARGS mission --perception psychic --out ${mission_out}/never
                EXPECT_RC 1 EXPECT_OUTPUT "--perception must be real or oracle, got 'psychic'")
vkloco_cli_test(MissionUnknownDepthSource ARGS mission --depth-source lidar --out ${mission_out}/never
                EXPECT_RC 1 EXPECT_OUTPUT "--depth-source must be render .* or raycast .*, got 'lidar'")
vkloco_cli_test(MissionDepthSourceNeedsTheRealPerception
                ARGS mission --perception oracle --depth-source raycast --out ${mission_out}/never
                EXPECT_RC 1 EXPECT_OUTPUT "--depth-source makes the head camera's depth, which only the real perception")
vkloco_cli_test(MissionMalformedFileNamesTheKey
                ARGS mission ${PROJECT_SOURCE_DIR}/tests/data/control/mission_missing_key.json --perception oracle
                     --out ${mission_out}/never
                EXPECT_RC 1 EXPECT_OUTPUT "mission_missing_key.json.*time_limit_s is missing")
vkloco_cli_test(MissionUnknownProfile ARGS mission --perception oracle --profile asimo --out ${mission_out}/never
                EXPECT_RC 1 EXPECT_OUTPUT "asimo")
vkloco_cli_test(MissionMapWithoutGroundTruth
                ARGS mission --map ${PROJECT_SOURCE_DIR}/tests/data/maps/version1.vklm --out ${mission_out}/never
                EXPECT_RC 1 EXPECT_OUTPUT "version1.vklm: the map has no groundtruth_T_map")

# vkloco-prof (issue 11): the real pipeline's regions in its JSON, trace and CSV; a
# report compared with itself passes; usage errors.
add_test(NAME cli.ProfRunOutputsHoldEveryStage
         COMMAND ${CMAKE_COMMAND} -DPROF=$<TARGET_FILE:vkloco-prof> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/prof_run
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_prof_outputs.cmake)
set_tests_properties(cli.ProfRunOutputsHoldEveryStage PROPERTIES ENVIRONMENT "VKLOCO_VALIDATION=1;LP_NUM_THREADS=2")
add_test(NAME cli.ProfRunOnASequence
         COMMAND ${CMAKE_COMMAND} -DVKLOCO=$<TARGET_FILE:vkloco> -DPROF=$<TARGET_FILE:vkloco-prof>
                 -DMODEL=${PROJECT_SOURCE_DIR}/assets/models/bobbin.glb -DOUT=${CMAKE_CURRENT_BINARY_DIR}/prof_sequence
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_prof_sequence.cmake)
set_tests_properties(cli.ProfRunOnASequence PROPERTIES ENVIRONMENT "VKLOCO_VALIDATION=1;LP_NUM_THREADS=2")
vkloco_cli_test(ProfRunNeedsAnInput PROGRAM vkloco-prof ARGS run EXPECT_RC 1
                EXPECT_OUTPUT "error: give one of --sequence DIR or --scenario NAME")
vkloco_cli_test(ProfCompareOfAMissingReport PROGRAM vkloco-prof ARGS compare /nonexistent/base.json /nonexistent/new.json
                EXPECT_RC 1 EXPECT_OUTPUT "/nonexistent/base.json")
vkloco_cli_test(ProfCompareBadThreshold PROGRAM vkloco-prof ARGS compare a.json b.json --threshold ten EXPECT_RC 1
                EXPECT_OUTPUT "--threshold must be a percentage")
vkloco_cli_test(ProfSweepLevelsShowsEveryLevelsStages PROGRAM vkloco-prof
                ARGS run --scenario bobbin-handheld --frames 1 --warmup 0 --timing timestamps --sweep levels
                EXPECT_RC 0 EXPECT_OUTPUT "median ms per frame, levels +1 +2 +3 +4.*icp <object> L3")
vkloco_cli_test(ProfSweepWorkgroupRunsEachCountOnAContextOfItsOwn PROGRAM vkloco-prof
                ARGS run --scenario bobbin-handheld --frames 1 --warmup 0 --timing submissions --sweep workgroup
                EXPECT_RC 0 EXPECT_OUTPUT "median ms per frame, workgroup +1 +2 +4 +8 +16 +32.*icp <object> L0")
vkloco_cli_test(ProfSweepUnknownParameter PROGRAM vkloco-prof ARGS run --scenario bobbin-handheld --sweep workgroups EXPECT_RC 1
                EXPECT_OUTPUT "--sweep must be levels, iterations, objects, resolution, triangles or workgroup, got 'workgroups'")

include(${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs.cmake)
