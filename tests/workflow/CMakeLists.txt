# The campaign workflow (workflow/Snakefile) run as a user would, with Snakemake
# (Debian package `snakemake`; the tests skip, exit 77, without it).
#   workflow_tiny_campaign  sample_data/campaigns/tiny.yaml through `snakemake --cores 2`:
#                           outputs, no redo, a failed run listed, a killed run resumed
#   workflow_adaptive_seeds min_runs / max_runs / ci_width: seeds added where the clog
#                           fraction's Wilson interval is wider than ci_width (tiny silo)
#   workflow_hostile_campaign  paths with quotes and shell code, ptv relative to the campaign
#                           file, duplicate keys, output "", a 1M-run grid (issue 23)
#   workflow_slurm          the Slurm profile: dry run always; a real run through a
#                           one-node Slurm on localhost when the script can start one as root
if(TARGET ptv)
  set(_wf_tmp ${CMAKE_CURRENT_BINARY_DIR}/tmp)
  add_test(NAME workflow_tiny_campaign
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_tiny_campaign.sh $<TARGET_FILE:ptv> ${PROJECT_SOURCE_DIR}
                   ${_wf_tmp}/tiny)
  set_tests_properties(workflow_tiny_campaign PROPERTIES LABELS "workflow;accuracy" TIMEOUT 900 SKIP_RETURN_CODE 77)
  add_test(NAME workflow_adaptive_seeds
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_adaptive_seeds.sh $<TARGET_FILE:ptv> ${PROJECT_SOURCE_DIR}
                   ${_wf_tmp}/adaptive)
  set_tests_properties(workflow_adaptive_seeds PROPERTIES LABELS "workflow;accuracy" TIMEOUT 900 SKIP_RETURN_CODE 77)
  add_test(NAME workflow_hostile_campaign
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_hostile_campaign.sh $<TARGET_FILE:ptv> ${PROJECT_SOURCE_DIR}
                   ${_wf_tmp}/hostile)
  set_tests_properties(workflow_hostile_campaign PROPERTIES LABELS "workflow;unit" TIMEOUT 300 SKIP_RETURN_CODE 77)
  add_test(NAME workflow_slurm
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_slurm.sh $<TARGET_FILE:ptv> ${PROJECT_SOURCE_DIR}
                   ${_wf_tmp}/slurm)
  set_tests_properties(workflow_slurm PROPERTIES LABELS "workflow;slurm" TIMEOUT 900 SKIP_RETURN_CODE 77
                       RUN_SERIAL TRUE)
endif()
