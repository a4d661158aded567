# cmake -DVKLOCO=<vkloco> -DPROF=<vkloco-prof> -DMODEL=<bobbin.glb> -DOUT=<folder> -P check_prof_sequence.cmake
# Profiles a sequence folder (four frames of bobbin-handheld from `vkloco synth`), the
# bobbin started from objects.txt's first pose: the report holds the tracker's and the
# mask's regions.
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${VKLOCO} synth --scenario bobbin-handheld --frames 4 --out ${OUT}/sequence --depth-only
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 120)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "vkloco synth exited ${rc}:\n${out}${err}")
endif()
execute_process(COMMAND ${PROF} run --sequence ${OUT}/sequence --model ${MODEL} --frames 3 --warmup 1
                        --json ${OUT}/run.json
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 120)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "vkloco-prof run --sequence exited ${rc}:\n${out}${err}")
endif()
file(READ ${OUT}/run.json report)
string(JSON frames GET "${report}" frames)
if(NOT frames EQUAL 3)
  message(FATAL_ERROR "run.json: frames is ${frames}, expected 3")
endif()
foreach(stage "icp bobbin L0" "mask and apply")
  string(FIND "${report}" "\"name\": \"${stage}\"" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "run.json has no region '${stage}':\n${report}")
  endif()
endforeach()
