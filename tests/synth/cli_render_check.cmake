# Smoke test of `ptv render`: run with -DPTV=<exe> -DOUT=<folder>.
file(REMOVE_RECURSE ${OUT} ${OUT}_truth.csv)
execute_process(COMMAND ${PTV} render --scene flow --n-frames 3 --frame-size-px 120,100 --radius-px 8
                        --noise 0.01 --bit-depth 16 -q -o ${OUT} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "ptv render failed (${rc})")
endif()
foreach(f frames/frame_000000.png frames/frame_000002.png truth.csv render.json)
  if(NOT EXISTS ${OUT}/${f})
    message(FATAL_ERROR "missing ${OUT}/${f}")
  endif()
endforeach()
file(STRINGS ${OUT}/truth.csv header LIMIT_COUNT 1)
if(NOT header STREQUAL "frame,particle,x,y,r")
  message(FATAL_ERROR "truth.csv header: ${header}")
endif()
# Re-render from the truth table into the same folder: refused without --overwrite.
execute_process(COMMAND ${PTV} render ${OUT}/truth.csv --frame-size-px 120,100 -q -o ${OUT}
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "overwrite")
  message(FATAL_ERROR "existing output folder not refused: ${err}")
endif()
# --overwrite does not delete the run's own input (issue 14): render from a copy.
execute_process(COMMAND ${PTV} render ${OUT}/truth.csv --frame-size-px 120,100 --frames 1:2 -q --overwrite -o ${OUT}
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "input")
  message(FATAL_ERROR "--overwrite of the folder holding the input not refused: ${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E copy ${OUT}/truth.csv ${OUT}_truth.csv)
execute_process(COMMAND ${PTV} render ${OUT}_truth.csv --frame-size-px 120,100 --frames 1:2 -q --overwrite -o ${OUT}
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR EXISTS ${OUT}/frames/frame_000000.png OR NOT EXISTS ${OUT}/frames/frame_000002.png)
  message(FATAL_ERROR "--frames 1:2 with --overwrite did not give frames 1..2 only")
endif()
# The crystal scene under a point light (issue 10): frames, and render.json says what was drawn.
file(REMOVE_RECURSE ${OUT}_lattice)
execute_process(COMMAND ${PTV} render --scene lattice --n-frames 2 --frame-size-px 120,100 --radius-px 8 --gap-px 0
                        --grains 2 --vacancy-frac 0.05 --faults 1 --lighting pointlight --light-px -50,-50,300
                        --shininess 30 --blur-px 2 -q -o ${OUT}_lattice RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT EXISTS ${OUT}_lattice/frames/frame_000001.png)
  message(FATAL_ERROR "ptv render --scene lattice --lighting pointlight failed (${rc}): ${err}")
endif()
file(READ ${OUT}_lattice/render.json meta)
foreach(want "\"scene\": \"lattice\"" "\"lighting\": \"pointlight\"" "\"gap_px\": 0.0" "\"shininess\": 30.0" "\"faults\": 1")
  string(FIND "${meta}" "${want}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "render.json lacks ${want}: ${meta}")
  endif()
endforeach()
# Shading flags without the point light are refused, not ignored.
execute_process(COMMAND ${PTV} render --scene lattice --n-frames 1 --frame-size-px 120,100 --radius-px 8 --ambient 0.1
                        -q -o ${OUT}_refused RESULT_VARIABLE rc ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "pointlight")
  message(FATAL_ERROR "--ambient with --lighting backlit not refused: ${err}")
endif()
execute_process(COMMAND ${PTV} render --scene lattice --n-frames 1 --frame-size-px 120,100 --radius-px 8 --lighting pointlight
                        --disk 0.5 -q -o ${OUT}_refused RESULT_VARIABLE rc ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "--disk")
  message(FATAL_ERROR "--disk with --lighting pointlight not refused: ${err}")
endif()
