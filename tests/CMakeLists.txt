include(Catch)

# Every test runs with HERTZMORPH_TEST_ENVIRONMENT (the top-level CMakeLists.txt says why).

add_library(test_main OBJECT test_main.cpp)
target_link_libraries(test_main PUBLIC Catch2::Catch2)

# A shared library that is not a contact-model plugin (no entry points), for the host's refusal test.
add_library(not_a_plugin MODULE not_a_plugin.cpp)
# The project's model behind a wrapper that records the host's lifecycle calls (test_lifecycle).
add_library(recording_plugin MODULE recording_plugin.cpp ${PROJECT_SOURCE_DIR}/contactmodel/hertzmorph_model.cpp
  ${PROJECT_SOURCE_DIR}/contactmodel/hertzmorph_law.cpp)
set_target_properties(recording_plugin PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_compile_definitions(recording_plugin PRIVATE HERTZMORPH_BUILDING_PLUGIN)
target_include_directories(recording_plugin PRIVATE ${PROJECT_SOURCE_DIR}/contactmodel)
target_link_libraries(recording_plugin PRIVATE hertzmorph_physics nlohmann_json::nlohmann_json)

function(hertzmorph_test name)
  add_executable(${name} ${name}.cpp $<TARGET_OBJECTS:test_main>)
  target_link_libraries(${name} PRIVATE harness_core Catch2::Catch2)
  target_compile_definitions(${name} PRIVATE
    HERTZMORPH_TEST_PLUGIN_PATH="$<TARGET_FILE:contactmodelmechanical3dhertzmorph>"
    HERTZMORPH_TEST_NOT_A_PLUGIN_PATH="$<TARGET_FILE:not_a_plugin>"
    HERTZMORPH_TEST_RECORDING_PLUGIN_PATH="$<TARGET_FILE:recording_plugin>")
  add_dependencies(${name} contactmodelmechanical3dhertzmorph not_a_plugin recording_plugin)
  catch_discover_tests(${name} TEST_PREFIX "${name}." PROPERTIES ENVIRONMENT "${HERTZMORPH_TEST_ENVIRONMENT}")
endfunction()

hertzmorph_test(test_ellipsoid)
hertzmorph_test(test_force_law)
hertzmorph_test(test_plugin)
hertzmorph_test(test_narrow_phase)
hertzmorph_test(test_twoparticle)
hertzmorph_test(test_engine)
hertzmorph_test(test_broad_phase)
hertzmorph_test(test_key_index)
hertzmorph_test(test_vtu)
hertzmorph_test(test_clump)
hertzmorph_test(test_triaxial)
hertzmorph_test(test_hostile)
hertzmorph_test(test_fuzz_regressions)
hertzmorph_test(test_parallel)
hertzmorph_test(test_fast_kernel)
hertzmorph_test(test_fast_contact)
# The LAMMPS front end's contact step (lammps/src/contact_kernel.cpp, free of LAMMPS), where it is built.
if(TARGET hertzmorph_lammps_styles)
  add_executable(test_lammps_contact_kernel test_lammps_contact_kernel.cpp $<TARGET_OBJECTS:test_main>
    ${PROJECT_SOURCE_DIR}/lammps/src/contact_kernel.cpp ${PROJECT_SOURCE_DIR}/contactmodel/hertzmorph_model.cpp
    ${PROJECT_SOURCE_DIR}/contactmodel/hertzmorph_law.cpp)
  target_include_directories(test_lammps_contact_kernel PRIVATE ${PROJECT_SOURCE_DIR}/lammps/src
                             ${PROJECT_SOURCE_DIR}/contactmodel)
  target_link_libraries(test_lammps_contact_kernel PRIVATE harness_core Catch2::Catch2)
  catch_discover_tests(test_lammps_contact_kernel TEST_PREFIX "lammps_contact_kernel."
                       PROPERTIES ENVIRONMENT "${HERTZMORPH_TEST_ENVIRONMENT}")
endif()
hertzmorph_test(test_periodic)
hertzmorph_test(test_analysis)
hertzmorph_test(test_lifecycle)
target_link_libraries(test_lifecycle PRIVATE ${CMAKE_DL_LIBS})

# The command line, end to end: the README's main command, exit codes, and the host not being
# linked against the plugin.
set(HARNESS $<TARGET_FILE:harness>)
add_test(NAME cli.twoparticle_P3_json_passes
  COMMAND sh -c "\"$0\" twoparticle --shape P3 --json | grep -q '\"passed\": true'" ${HARNESS})
# Every output names the source revision it was built from (git describe; "unknown" without git).
add_test(NAME cli.twoparticle_json_records_revision
  COMMAND sh -c "\"$0\" twoparticle --shape P3 --json | grep -Eq '\"hertzmorph_revision\": \"[0-9a-zA-Z.+-]+\"'" ${HARNESS})
# Each checks the exit code and the message: expect_exit CODE PATTERN -- command...
set(EXPECT ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.sh)
add_test(NAME cli.unknown_shape_exits_2
  COMMAND sh ${EXPECT} 2 "valid shapes are P1" ${HARNESS} twoparticle --shape P9)
add_test(NAME cli.nan_omega_exits_2
  COMMAND sh ${EXPECT} 2 "--omega: 'nan' is not a finite number" ${HARNESS} twoparticle --omega nan --sphericity 0.25 --de 0.0063)
add_test(NAME cli.missing_material_exits_2
  COMMAND sh ${EXPECT} 2 "cannot open input file" ${HARNESS} twoparticle --material /nonexistent/material.json)
add_test(NAME cli.bad_plugin_path_exits_2
  COMMAND sh ${EXPECT} 2 "contact-model plugin not found" ${HARNESS} plugin-info --model /nonexistent/plugin.so)
add_test(NAME cli.out_of_range_de_exits_2
  COMMAND sh ${EXPECT} 2 "--de: '1e300' is out of range" ${HARNESS} twoparticle --omega 0.5 --sphericity 0.25 --de 1e300)
add_test(NAME cli.shape_and_custom_exits_2
  COMMAND sh ${EXPECT} 2 "give one" ${HARNESS} twoparticle --shape P2 --omega 0.5 --sphericity 0.25 --de 0.0063)
add_test(NAME cli.validate_twenty_cases_pass
  COMMAND sh -c "\"$0\" validate --no-plots --out \"$1\" | grep -q '20 cases.*all passed'" ${HARNESS} ${CMAKE_CURRENT_BINARY_DIR}/validate_out)
add_test(NAME cli.triaxial_unknown_sample_exits_2
  COMMAND sh ${EXPECT} 2 "valid samples are Shape1" ${HARNESS} triaxial --sample Shape9)
add_test(NAME cli.triaxial_strain_out_of_range_exits_2
  COMMAND sh ${EXPECT} 2 "--strain: '0.9' is out of range" ${HARNESS} triaxial --strain 0.9)
add_test(NAME cli.triaxial_nan_inertial_number_exits_2
  COMMAND sh ${EXPECT} 2 "--inertial-number: 'nan' is not a finite number" ${HARNESS} triaxial --inertial-number nan)
add_test(NAME cli.triaxial_resume_without_checkpoint_exits_2
  COMMAND sh ${EXPECT} 2 "checkpoint /nonexistent/checkpoint.hmc: cannot open it" ${HARNESS} triaxial --resume /nonexistent)
add_test(NAME cli.triaxial_unknown_boundary_exits_2
  COMMAND sh ${EXPECT} 2 "--boundary: bogus not in" ${HARNESS} triaxial --boundary bogus)
# P3 at 6.3 mm: c = 3.15 mm / 0.25^(1/3) = 5.000 mm, V = (4/3) pi 3.15^3 = 130.92 mm^3. The cell must
# keep 4.3 c = 21.50 mm at 25 % strain: N >= 0.74 (21.50 / 0.75)^3 / 130.92 = 133.2, so 134.
add_test(NAME cli.triaxial_periodic_cell_too_small_exits_2
  COMMAND sh ${EXPECT} 2 "--particles = 30: a periodic cell of 30 bodies .* use at least 134 particles" ${HARNESS} triaxial --particles 30)
add_test(NAME cli.triaxial_custom_particle_needs_all_three_exits_2
  COMMAND sh ${EXPECT} 2 "needs all of --omega, --sphericity and --de" ${HARNESS} triaxial --omega 0.5)
# A tiny triaxial end to end, then the same split in two by --stop-at-step (exit 130) and --resume:
# short enough for the sanitizer stage, which skips the two long triaxial test cases.
set(TINY triaxial --boundary walls --particles 30 --strain 0.004 --max-stage-steps 2000 --accept-unconfined --no-plots --no-progress --checkpoint-interval 0)
add_test(NAME cli.triaxial_tiny_run_writes_summary
  COMMAND sh -c "d=\"$1\"; shift; rm -rf \"$d\" && \"$0\" \"$@\" --out \"$d\" && test -s \"$d/summary.json\" && test -s \"$d/vtu/triaxial.pvd\""
          ${HARNESS} ${CMAKE_CURRENT_BINARY_DIR}/tiny_triaxial ${TINY})
add_test(NAME cli.triaxial_stop_and_resume
  COMMAND sh -c "d=\"$1\"; shift; rm -rf \"$d\"; \"$0\" \"$@\" --out \"$d\" --stop-at-step 3000; test $? -eq 130 && test -s \"$d/checkpoint.hmc\" && \"$0\" triaxial --resume \"$d\" --no-progress && test -s \"$d/summary.json\" && test ! -e \"$d/checkpoint.hmc\""
          ${HARNESS} ${CMAKE_CURRENT_BINARY_DIR}/tiny_resume ${TINY})
# A mixed assembly (P1 and P5, two materials: data/mix_p1_p5_glass.json) end to end, and a mixed pair in collide.
add_test(NAME cli.triaxial_tiny_mixed_materials
  COMMAND sh -c "d=\"$1\"; shift; rm -rf \"$d\" && \"$0\" \"$@\" --out \"$d\" && grep -q '\"young_modulus\": 70000000000.0' \"$d/summary.json\""
          ${HARNESS} ${CMAKE_CURRENT_BINARY_DIR}/tiny_mixed ${TINY} --mix ${PROJECT_SOURCE_DIR}/data/mix_p1_p5_glass.json)
add_test(NAME cli.collide_mixed_pair
  COMMAND sh -c "\"$0\" collide --a P5 --b P1 --material-a \"$1\" --json | tr -d ' \\n' | grep -q '\"material_a\":{\"density\":2500.0,\"friction\":0.5'"
          ${HARNESS} ${PROJECT_SOURCE_DIR}/data/material_glass.json)
add_test(NAME cli.bench_bed_zero_particles_exits_2
  COMMAND sh ${EXPECT} 2 "--particles: '0' is out of range" ${HARNESS} bench bed --particles 0)
# The peer scripts (bench/peers/common.sh): bad arguments exit 2 naming the value and the range,
# before any peer binary is looked for.
set(PEERS ${PROJECT_SOURCE_DIR}/bench/peers)
add_test(NAME cli.peer_script_bad_reps_exits_2
  COMMAND sh ${EXPECT} 2 "run_peer.sh: reps = '0'; valid: an integer >= 1 [(]3 or more" bash ${PEERS}/run_peer.sh --reps 0)
add_test(NAME cli.liggghts_script_missing_value_exits_2
  COMMAND sh ${EXPECT} 2 "run_liggghts.sh: --steps needs a value" bash ${PEERS}/run_liggghts.sh --steps)
add_test(NAME cli.bench_bed_nan_dt_exits_2
  COMMAND sh ${EXPECT} 2 "--dt: 'nan' is not a finite number" ${HARNESS} bench bed --dt nan)
add_test(NAME cli.bench_suite_unknown_section_exits_2
  COMMAND sh ${EXPECT} 2 "section 'fast' is unknown" ${HARNESS} bench suite --sections fast --out ${CMAKE_CURRENT_BINARY_DIR}/bench_unknown)
# A tiny bed end to end: built into a fresh cache, timed on two threads, JSON fields present.
add_test(NAME cli.bench_bed_tiny_json
  COMMAND sh -c "d=\"$1\"; shift; rm -rf \"$d\" && \"$0\" bench bed --shape P1 --particles 40 --box 0.03 --steps 20 --threads 2 --json --cache \"$d\" > \"$d.json\" && grep -q '\"particle_steps_per_second\"' \"$d.json\" && grep -q '\"contacts_per_particle\"' \"$d.json\" && grep -q '\"built_now\": true' \"$d.json\""
          ${HARNESS} ${CMAKE_CURRENT_BINARY_DIR}/bench_bed_cache)
# --threads defaults to 0, automatic: every core, at most one per 256 bodies, so a 40-body bed runs on
# one thread on any machine; the report names the count used and the count asked for.
add_test(NAME cli.bench_bed_threads_automatic_by_default
  COMMAND sh -c "d=\"$1\"; rm -rf \"$d\" && \"$0\" bench bed --shape P1 --particles 40 --box 0.03 --steps 5 --json --cache \"$d\" > \"$d.json\" && grep -q '\"threads\": 1,' \"$d.json\" && grep -q '\"threads_requested\": 0,' \"$d.json\" && \"$0\" bench bed --shape P1 --particles 40 --box 0.03 --steps 5 --threads 3 --json --cache \"$d\" > \"$d.json\" && grep -q '\"threads\": 3,' \"$d.json\" && grep -q '\"threads_requested\": 3,' \"$d.json\""
          ${HARNESS} ${CMAKE_CURRENT_BINARY_DIR}/bench_bed_threads_cache)
# Building a bed shows progress with an ETA from the start (set-up, fall, settle), on stderr.
add_test(NAME cli.bench_bed_build_shows_progress
  COMMAND sh -c "d=\"$1\"; rm -rf \"$d\" && \"$0\" bench bed --shape P1 --particles 40 --box 0.03 --steps 5 --cache \"$d\" 2>&1 >/dev/null | grep 'bed set-up' -A100 | grep -q 'bed fall .*ETA'"
          ${HARNESS} ${CMAKE_CURRENT_BINARY_DIR}/bench_bed_progress_cache)
# Class 8: a slow impact ends when the contact force is zero and the bodies separate (it ran out of
# time waiting for the bodies to leave the detection margin).
add_test(NAME cli.reliability_collide_slow_impact_parts
  COMMAND sh -c "\"$0\" collide --a P1 --b wall --velocity 0.001 --dt 1e-8 --json | grep -q '\"restitution_normal\"'" ${HARNESS})
# Class 7: a negative value for an unsigned option (it wrapped to 2^64 - 1) and an empty string are
# refused, naming the option.
add_test(NAME cli.reliability_negative_unsigned_refused
  COMMAND sh ${EXPECT} 2 "--seed: '-1' is negative" ${HARNESS} triaxial --seed -1 --particles 30)
add_test(NAME cli.reliability_empty_material_refused
  COMMAND sh ${EXPECT} 2 "--material: an empty string is not a valid value" ${HARNESS} twoparticle --material "")
# Class 7: a campaign checks what its runs will be given before it starts one (it used to launch
# ten runs that each failed): a missing material file and a missing plugin are refused, exit 2,
# and no campaign directory is made.
add_test(NAME cli.campaign_unknown_sample_exits_2
  COMMAND sh ${EXPECT} 2 "--samples: 'Shape9' is not a campaign sample; valid samples are Shape1, Shape2" ${HARNESS} campaign --samples Shape1,Shape9 --out ${CMAKE_CURRENT_BINARY_DIR}/campaign_unknown_sample)
add_test(NAME cli.reliability_campaign_checks_before_launch
  COMMAND sh -c "rm -rf \"$1\"; sh \"$2\" 2 'no-such-material.json' \"$0\" campaign --material no-such-material.json --out \"$1\" && \
                 sh \"$2\" 2 'no-such-plugin.so' \"$0\" --model no-such-plugin.so campaign --out \"$1\" && test ! -e \"$1\""
          ${HARNESS} ${CMAKE_CURRENT_BINARY_DIR}/reliability/campaign_checks ${EXPECT})
# Class 7: every range --help shows is the range enforced, at both ends, for every command.
add_test(NAME cli.reliability_help_ranges_enforced
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/help_ranges.py ${HARNESS})
# Issue 30: the fast kernel's validate and collide reports against the batch kernel's, to 1e-9.
add_test(NAME cli.fast_kernel_validate_and_collide_match_reference
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/kernel_equivalence.py ${HARNESS} ${CMAKE_CURRENT_BINARY_DIR}/kernel_equivalence)
# A stopped run resumes under the kernel its checkpoint was written with; another family is refused by name.
add_test(NAME cli.triaxial_resume_keeps_its_kernel
  COMMAND sh -c "rm -rf \"$1\"; \"$0\" triaxial --particles 60 --strain 0.001 --kernel batch --out \"$1\" --no-vtu --no-plots --no-progress --accept-unconfined --stop-at-step 3000 >/dev/null 2>&1; \
                 test $? -eq 130 && sh \"$2\" 2 'written under kernel pfc or batch' \"$0\" triaxial --resume \"$1\" --kernel fast && \
                 \"$0\" triaxial --resume \"$1\" --no-progress >/dev/null && grep -q '\"kernel\": \"batch\"' \"$1\"/summary.json"
          ${HARNESS} ${CMAKE_CURRENT_BINARY_DIR}/resume_kernel ${EXPECT})
add_test(NAME cli.plugin_info_lists_name
  COMMAND sh -c "\"$0\" plugin-info | grep -q 'contactmodelmechanical3dhertzmorph'" ${HARNESS})
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  add_test(NAME cli.harness_not_linked_to_plugin
    COMMAND sh -c "! ldd \"$0\" | grep -q contactmodelmechanical" ${HARNESS})
endif()

# The PFC adapter (contactmodel/pfc, built when Qt 5 Core is found) driven as PFC drives a
# contact-model DLL, through a fake PFC host, against the native plugin: docs/pfc.md.
if(TARGET contactmodelmechanical3dhertzmorph_pfc)
  add_executable(test_pfc_adapter pfc/test_pfc_adapter.cpp pfc/fake_pfc_host.cpp $<TARGET_OBJECTS:test_main>)
  target_include_directories(test_pfc_adapter PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/pfc)
  target_link_libraries(test_pfc_adapter PRIVATE harness_core pfc_sdk_standin Catch2::Catch2 ${CMAKE_DL_LIBS})
  target_compile_definitions(test_pfc_adapter PRIVATE
    HERTZMORPH_TEST_PLUGIN_PATH="$<TARGET_FILE:contactmodelmechanical3dhertzmorph>"
    HERTZMORPH_TEST_PFC_PLUGIN_PATH="$<TARGET_FILE:contactmodelmechanical3dhertzmorph_pfc>"
    HERTZMORPH_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  add_dependencies(test_pfc_adapter contactmodelmechanical3dhertzmorph contactmodelmechanical3dhertzmorph_pfc)
  catch_discover_tests(test_pfc_adapter TEST_PREFIX "test_pfc_adapter." PROPERTIES ENVIRONMENT "${HERTZMORPH_TEST_ENVIRONMENT}")
  # Save in one process, restore and continue in another, against an uninterrupted run: bit
  # for bit (tests/pfc/pfc_archive_process.cpp). Its own temporary folder, removed after.
  add_executable(pfc_archive_process pfc/pfc_archive_process.cpp pfc/fake_pfc_host.cpp)
  target_include_directories(pfc_archive_process PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/pfc)
  target_link_libraries(pfc_archive_process PRIVATE harness_core pfc_sdk_standin ${CMAKE_DL_LIBS})
  target_compile_definitions(pfc_archive_process PRIVATE
    HERTZMORPH_TEST_PFC_PLUGIN_PATH="$<TARGET_FILE:contactmodelmechanical3dhertzmorph_pfc>"
    HERTZMORPH_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  add_dependencies(pfc_archive_process contactmodelmechanical3dhertzmorph_pfc)
  add_dependencies(test_pfc_adapter pfc_archive_process)
  add_test(NAME pfc.archive_save_restore_across_processes
    COMMAND sh -c "d=$(mktemp -d \"\${TMPDIR:-/tmp}/pfc_archive.XXXXXX\") || exit 1; trap 'rm -rf \"$d\"' EXIT; \
      \"$0\" uninterrupted \"$d/uninterrupted.txt\" && \"$0\" save \"$d/model.sav\" && \
      \"$0\" restore \"$d/model.sav\" \"$d/restored.txt\" && \
      test \"$(wc -l < \"$d/restored.txt\")\" -eq 100 && grep -q ' slip 1' \"$d/restored.txt\" && \
      cmp \"$d/uninterrupted.txt\" \"$d/restored.txt\""
      $<TARGET_FILE:pfc_archive_process>)
  set_tests_properties(pfc.archive_save_restore_across_processes PROPERTIES ENVIRONMENT "${HERTZMORPH_TEST_ENVIRONMENT}")
endif()

# Issue 15 (docs/reliability.md, "Failure classes"): test_reliability (Catch2) and the command-line
# classes below. The hostile plugin misbehaves on command (HERTZMORPH_HOSTILE, tests/hostile_plugin.cpp).
add_library(hostile_plugin MODULE hostile_plugin.cpp ${PROJECT_SOURCE_DIR}/contactmodel/hertzmorph_model.cpp
  ${PROJECT_SOURCE_DIR}/contactmodel/hertzmorph_law.cpp)
set_target_properties(hostile_plugin PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_compile_definitions(hostile_plugin PRIVATE HERTZMORPH_BUILDING_PLUGIN)
target_include_directories(hostile_plugin PRIVATE ${PROJECT_SOURCE_DIR}/contactmodel)
target_link_libraries(hostile_plugin PRIVATE hertzmorph_physics nlohmann_json::nlohmann_json)
hertzmorph_test(test_reliability)
target_compile_definitions(test_reliability PRIVATE HERTZMORPH_TEST_HOSTILE_PLUGIN_PATH="$<TARGET_FILE:hostile_plugin>")
add_dependencies(test_reliability hostile_plugin)
set(HOSTILE $<TARGET_FILE:hostile_plugin>)
set(PLUGIN $<TARGET_FILE:contactmodelmechanical3dhertzmorph>)
set(REL ${CMAKE_CURRENT_BINARY_DIR}/reliability)
# 1: a device as a checkpoint is refused at once.
add_test(NAME cli.reliability_device_checkpoint_refused
  COMMAND sh -c "rm -rf \"$1\" && mkdir -p \"$1\" && ln -s /dev/zero \"$1/checkpoint.hmc\" && sh \"$2\" 2 \"checkpoint .* is a character device\" \"$0\" triaxial --resume \"$1\""
          ${HARNESS} ${REL}/device ${EXPECT})
# The refusal is immediate; a regression that reads the device without end is stopped by ctest.
set_tests_properties(cli.reliability_device_checkpoint_refused PROPERTIES TIMEOUT 300)
# 2: INT, TERM and HUP stop a run with its checkpoint, before the sample is made, in a preparation
# stage or while shearing: each signal is sent when the run's log shows the stage's line, never
# after a fixed time (tests/reliability_signal.sh).
set(SIGNAL_TEST ${CMAKE_CURRENT_SOURCE_DIR}/reliability_signal.sh)
add_test(NAME cli.reliability_sigINT_checkpoints COMMAND sh ${SIGNAL_TEST} ${HARNESS} ${REL}/sigINT INT "^compaction .* 10[.]0%")
add_test(NAME cli.reliability_sigTERM_checkpoints COMMAND sh ${SIGNAL_TEST} ${HARNESS} ${REL}/sigTERM TERM "^isotropic .* 50[.]0%")
add_test(NAME cli.reliability_sigHUP_checkpoints COMMAND sh ${SIGNAL_TEST} ${HARNESS} ${REL}/sigHUP HUP "^shearing .* 10[.]0%")
add_test(NAME cli.reliability_sigHUP_at_start_checkpoints COMMAND sh ${SIGNAL_TEST} ${HARNESS} ${REL}/sig_start HUP start)
# 2: a command without a checkpoint stops on a signal with a message and an exit status, not by the signal.
add_test(NAME cli.reliability_sigterm_twoparticle_exits_143
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/reliability_signal_twoparticle.sh ${HARNESS} ${REL}/twoparticle_term)
# 2: a closed pipe never loses a run: the run finishes and writes its summary.
add_test(NAME cli.reliability_closed_pipe_keeps_run
  COMMAND sh -c "rm -rf \"$1\"; \"$0\" triaxial --boundary walls --particles 30 --strain 0.004 --max-stage-steps 2000 --accept-unconfined --no-plots --checkpoint-interval 0 --out \"$1\" 2>&1 | head -c 20 >/dev/null; test -s \"$1/summary.json\""
          ${HARNESS} ${REL}/pipe)
# 3: a directory belongs to one run.
add_test(NAME cli.reliability_new_run_over_interrupted_one_refused
  COMMAND sh -c "d=\"$1\"; e=\"$2\"; shift 2; rm -rf \"$d\"; \"$0\" \"$@\" --out \"$d\" --stop-at-step 300; test $? -eq 130 || exit 1; sh \"$e\" 2 \"already holds a run .*--resume\" \"$0\" \"$@\" --out \"$d\" || exit 1; \"$0\" \"$@\" --out \"$d\" --overwrite && test -s \"$d/summary.json\" && test ! -e \"$d/checkpoint.hmc\""
          ${HARNESS} ${REL}/owned ${EXPECT} ${TINY})
add_test(NAME cli.reliability_empty_resume_refused
  COMMAND sh ${EXPECT} 2 "--resume: an empty string is not a valid value" ${HARNESS} triaxial --resume "")
add_test(NAME cli.reliability_unwritable_out_refused_before_work
  COMMAND sh ${EXPECT} 2 "--out /proc/hertzmorph/x: cannot create" ${HARNESS} twoparticle --out /proc/hertzmorph/x)
# 4: the plugin boundary from the command line.
add_test(NAME cli.reliability_huge_plugin_force_exits_1
  COMMAND env HERTZMORPH_HOSTILE=huge_force sh ${EXPECT} 1 "contactmodelmechanical3dhostile .*getForce[(][)] returned .*1e[+]300" ${HARNESS} --model ${HOSTILE} collide --a P3 --b wall)
add_test(NAME cli.reliability_nonstd_plugin_exception_exits_1
  COMMAND env HERTZMORPH_HOSTILE=throw_int sh ${EXPECT} 1 "forceDisplacementLaw[(][)] threw an exception that is not a std::exception" ${HARNESS} --model ${HOSTILE} twoparticle)
add_test(NAME cli.reliability_truncated_plugin_refused
  COMMAND sh -c "mkdir -p \"$1\" && head -c 200000 \"$2\" > \"$1/cut.so\" && sh \"$3\" 2 \"truncated\" \"$0\" --model \"$1/cut.so\" plugin-info"
          ${HARNESS} ${REL} ${PLUGIN} ${EXPECT})
add_test(NAME cli.reliability_relative_plugin_path
  COMMAND sh -c "cd \"$(dirname \"$1\")\" && \"$0\" --model \"$(basename \"$1\")\" plugin-info --json | grep -q '\"hash\"'" ${HARNESS} ${PLUGIN})
# 5: budgets.
add_test(NAME cli.reliability_twoparticle_budget_refused
  COMMAND sh ${EXPECT} 2 "--dt = 1e-16 s: .*7e[+]10 steps" ${HARNESS} twoparticle --dt 1e-16)
add_test(NAME cli.reliability_triaxial_budget_refused
  COMMAND sh ${EXPECT} 2 "--wall-speed = 1e-308: .*budget" ${HARNESS} triaxial --wall-speed 1e-308)
# Issue 33, class 4: budgets in work, refused at once (exit 2) with the estimate, the setting that
# would fit and --exceed-budget. The estimates by hand: P3's automatic timestep is 1.45e-6 s
# (docs/validation.md), so shearing to 0.25 at 1e-3/s takes 0.25 / (1e-3 x 1.45e-6) = 1.72e8 steps,
# plus the quick scale's two preparation caps of 40,000: 1.72e8 steps, x 1e5 bodies = 1.72e13
# body-steps, over 1e11, and 1e11 / 1.72e8 = 580 particles fit. 4,000-pebble clumps: the quick
# default's steps (80,000 + 0.25 / (5e-4 / (6.3e-3 sqrt(2500 / 4e5))) / 1.45e-6 = 2.5e5), x 1e5 x
# 4,000 = 1e14. The paper scale of 1 mm spheres: 0.64 x 0.07^3 / (pi / 6 x 1e-9) = 419,252 bodies,
# past --particles' 1e5. A row a step: 1.72e8 rows. A checkpoint every 1e-300 s: 500 bodies x 5,000
# bytes + (0.25 / 0.0025 + 1 + 80,000 / 2,000 + 3) rows x 250 bytes = 2.54e6 bytes. bench bed of
# 1e6 bodies x 1e9 steps: 1e15 body-steps, over 1e12.
add_test(NAME cli.reliability_budget_body_steps_refused
  COMMAND sh ${EXPECT} 2 "--particles = 100000: the run would take about 1[.]72e13 body-steps .* at most 580 particles fit.*--exceed-budget"
          ${HARNESS} triaxial --particles 100000 --strain-rate 1e-3)
add_test(NAME cli.reliability_budget_pebbles_refused
  COMMAND sh ${EXPECT} 2 "--particles = 100000: the run would take about 1[.]0.e14 body-steps [(]100000 bodies of 4000 pebbles"
          ${HARNESS} triaxial --geometry clump --spheres 4000 --particles 100000)
add_test(NAME cli.reliability_budget_paper_scale_count_refused
  COMMAND sh ${EXPECT} 2 "--particles = 419252 [(]the paper scale of custom.* valid range is \\[0, 100000\\]"
          ${HARNESS} triaxial --scale paper --omega 1 --sphericity 1 --de 0.001)
add_test(NAME cli.reliability_budget_history_rows_refused
  COMMAND sh ${EXPECT} 2 "--output-interval = 1e-300: the history would hold about 1[.]72e8 rows"
          ${HARNESS} triaxial --output-interval 1e-300 --strain-rate 1e-3)
add_test(NAME cli.reliability_budget_checkpoint_rate_refused
  COMMAND sh ${EXPECT} 2 "--checkpoint-interval = 1e-300 s: a checkpoint of about 2[.]54e6 bytes"
          ${HARNESS} triaxial --checkpoint-interval 1e-300)
add_test(NAME cli.reliability_budget_bench_bed_refused
  COMMAND sh ${EXPECT} 2 "--particles = 1000000: the bench would take about 1e15 body-steps"
          ${HARNESS} bench bed --particles 1000000 --steps 1000000000)
# A campaign's total: 100 replicates of the nine distinct paper-scale samples (Size3 is Shape3) are
# 900 runs, ten times over 3e11 (27 of them take about 3e10).
add_test(NAME cli.reliability_budget_campaign_total_refused
  COMMAND sh ${EXPECT} 2 "campaign: 900 runs would take about [0-9.]+e11 body-steps together, beyond the budget of 3e11 .*--replicates.*--exceed-budget"
          ${HARNESS} campaign --scale paper --replicates 100 --no-plots --out ${REL}/campaign_total)
# ... and --exceed-budget starts the run (stopped at its first step: exit 130).
add_test(NAME cli.reliability_budget_exceeded_on_request
  COMMAND sh -c "rm -rf \"$1\"; \"$0\" triaxial --boundary walls --particles 30 --output-interval 1e-300 --strain-rate 1e-3 --exceed-budget --no-plots --no-progress --checkpoint-interval 0 --stop-at-step 1 --out \"$1\"; test $? -eq 130 && test -s \"$1/checkpoint.hmc\""
          ${HARNESS} ${REL}/budget_exceeded)
set_tests_properties(cli.reliability_budget_body_steps_refused cli.reliability_budget_pebbles_refused
  cli.reliability_budget_paper_scale_count_refused cli.reliability_budget_history_rows_refused
  cli.reliability_budget_checkpoint_rate_refused cli.reliability_budget_bench_bed_refused
  cli.reliability_budget_campaign_total_refused PROPERTIES TIMEOUT 10)
# Issue 33, class 7: results that mean nothing end with exit 1 and a diagnosis, not a table
# (tests/reliability_confinement.sh).
foreach(mode pressure servo)
  add_test(NAME cli.reliability_meaningless_${mode}_exits_1
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/reliability_confinement.sh ${HARNESS} ${REL}/meaningless_${mode} ${EXPECT} ${mode})
endforeach()

# 6: a failed write to standard output exits 1 with the message (was: 0).
add_test(NAME cli.reliability_stdout_full_exits_1
  COMMAND sh -c "out=$(\"$0\" twoparticle --json 2>&1 >/dev/full); rc=$?; echo \"$out\"; test $rc -eq 1 && echo \"$out\" | grep -q 'writing standard output failed'" ${HARNESS})
# 6 (issue 33, class 3): a file-size limit makes a write fail with a message naming the file and
# exit 1 (it killed every command by SIGXFSZ, exit 153), and leaves no half-written file. The limit
# is the plugin's size (its private copy must be written: 0.3 MB in Release, 15 MB under the
# sanitizers) plus 16 MiB, in the shell's 512-byte blocks; the history of --dt 2e-11 is larger
# (3.5e5 rows, about 76 MB).
add_test(NAME cli.reliability_file_size_limit_exits_1
  COMMAND sh -c "rm -rf \"$1\"; blocks=$(( ($(wc -c < \"$2\") + 16777216) / 512 )); out=$(ulimit -f $blocks; \"$0\" twoparticle --dt 2e-11 --out \"$1\" 2>&1); rc=$?; echo \"$out\"; test $rc -eq 1 && echo \"$out\" | grep -q 'cannot write .*twoparticle_P3_paper_history.csv.*File too large' && test -z \"$(ls -A \"$1\")\""
          ${HARNESS} ${REL}/file_size_limit ${PLUGIN})
# Issue 33, class 6: bench bed's output places are checked before the bed is built (a bed of 10^5
# bodies takes minutes): an unwritable --cache or --export-lammps is refused at once, exit 2.
add_test(NAME cli.reliability_bench_outputs_checked_before_work
  COMMAND sh -c "sh \"$1\" 2 '--cache /proc/hertzmorph/cache: cannot create' \"$0\" bench bed --particles 100000 --cache /proc/hertzmorph/cache && \
                 sh \"$1\" 2 '--export-lammps /proc/hertzmorph: cannot create' \"$0\" bench bed --particles 100000 --cache \"$2\" --export-lammps /proc/hertzmorph/bed.data && \
                 test ! -e \"$2\"/bed-*"
          ${HARNESS} ${EXPECT} ${REL}/bench_outputs_cache)
# A regression builds the 10^5-body bed before refusing: bounded here rather than by the default.
set_tests_properties(cli.reliability_bench_outputs_checked_before_work PROPERTIES TIMEOUT 120)
# Issue 33, class 2: every number as typed (harness/cli/number.h): whitespace, prefixes, overflow,
# underflow and angles refused naming the option; leading zeros decimal.
add_test(NAME cli.reliability_numbers_as_typed
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/numbers_as_typed.sh ${HARNESS} ${REL}/numbers_as_typed)

# Issue 33: a run directory belongs to one live run (hertzmorph.lock), a campaign's runs die with it,
# a failed last write keeps the finished run, a damaged or replaced plugin file cannot crash the host.
# Each test acts when a run's log shows an event (tests/wait_for_log.sh); TIMEOUT bounds a hang.
set(RUN_DIRECTORY_TEST ${CMAKE_CURRENT_SOURCE_DIR}/reliability_run_directory.sh)
set(CAMPAIGN_TEST ${CMAKE_CURRENT_SOURCE_DIR}/reliability_campaign.sh)
add_test(NAME cli.reliability_second_run_into_running_one_refused COMMAND sh ${RUN_DIRECTORY_TEST} ${HARNESS} ${REL}/busy_out out)
add_test(NAME cli.reliability_resume_of_running_run_refused COMMAND sh ${RUN_DIRECTORY_TEST} ${HARNESS} ${REL}/busy_resume resume)
add_test(NAME cli.reliability_failed_final_write_keeps_run COMMAND sh ${RUN_DIRECTORY_TEST} ${HARNESS} ${REL}/final_write final_write)
add_test(NAME cli.reliability_plugin_rewritten_during_run COMMAND sh ${RUN_DIRECTORY_TEST} ${HARNESS} ${REL}/plugin_swap plugin_swap ${PLUGIN})
add_test(NAME cli.reliability_second_campaign_into_running_one_refused COMMAND sh ${CAMPAIGN_TEST} ${HARNESS} ${REL}/campaign_two two)
add_test(NAME cli.reliability_sigkill_campaign_leaves_no_run COMMAND sh ${CAMPAIGN_TEST} ${HARNESS} ${REL}/campaign_sigkill sigkill)
add_test(NAME cli.reliability_campaign_refuses_running_replicate COMMAND sh ${CAMPAIGN_TEST} ${HARNESS} ${REL}/campaign_replicate replicate)
set_tests_properties(cli.reliability_second_run_into_running_one_refused cli.reliability_resume_of_running_run_refused
  cli.reliability_failed_final_write_keeps_run cli.reliability_plugin_rewritten_during_run
  cli.reliability_second_campaign_into_running_one_refused cli.reliability_sigkill_campaign_leaves_no_run
  cli.reliability_campaign_refuses_running_replicate PROPERTIES TIMEOUT 600)
# A plugin whose dynamic section is zeroed, filled with 0xff, or whose PT_DYNAMIC header is zeroed
# (each crashed dlopen, or was refused only by it): exit 2 naming the file and what is wrong.
foreach(damage zeroed filled header-zeroed)
  add_test(NAME cli.reliability_plugin_dynamic_${damage}_refused
    COMMAND sh -c "mkdir -p \"$1\" && python3 \"$2\" $3 \"$4\" \"$1/$3.so\" && sh \"$5\" 2 \"contact-model plugin $1/$3.so is damaged: .*dynamic section\" \"$0\" --model \"$1/$3.so\" plugin-info"
            ${HARNESS} ${REL}/damaged_plugin ${CMAKE_CURRENT_SOURCE_DIR}/cli/damage_elf.py ${damage} ${PLUGIN} ${EXPECT})
endforeach()

# The same environment for the tests added here by add_test (the command-line tests).
get_property(hertzmorph_cli_tests DIRECTORY PROPERTY TESTS)
set_property(TEST ${hertzmorph_cli_tests} APPEND PROPERTY ENVIRONMENT "${HERTZMORPH_TEST_ENVIRONMENT}")
