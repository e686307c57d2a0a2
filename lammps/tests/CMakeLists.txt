# ctest -R lammps: the LAMMPS front end against the harness (the same answers) and against itself on
# one and two MPI ranks. Each test is a Python script that runs both programs and compares.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
set(HM_LMP $<TARGET_FILE:hertzmorph-lmp>)
set(HM_HARNESS $<TARGET_FILE:harness>)
set(HM_DIR ${CMAKE_CURRENT_SOURCE_DIR})
# mpirun as CI runs it (as root in a container, more ranks than cores allowed).
set(HM_MPIRUN ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe)

add_test(NAME lammps_twoparticle
         COMMAND Python3::Interpreter ${HM_DIR}/twoparticle.py --lmp ${HM_LMP} --harness ${HM_HARNESS}
                 --deck ${HM_DIR}/twoparticle.lmp --out ${CMAKE_CURRENT_BINARY_DIR}/twoparticle)
add_test(NAME lammps_twoparticle_np2
         COMMAND Python3::Interpreter ${HM_DIR}/twoparticle.py --lmp ${HM_LMP} --harness ${HM_HARNESS}
                 --deck ${HM_DIR}/twoparticle.lmp --out ${CMAKE_CURRENT_BINARY_DIR}/twoparticle_np2
                 --mpirun "${MPIEXEC_EXECUTABLE};--allow-run-as-root;--oversubscribe;-np;2")
set_tests_properties(lammps_twoparticle lammps_twoparticle_np2 PROPERTIES TIMEOUT 300)

add_test(NAME lammps_ranks_np1_np2
         COMMAND Python3::Interpreter ${HM_DIR}/ranks.py --lmp ${HM_LMP} --deck ${HM_DIR}/bed_ranks.lmp
                 --out ${CMAKE_CURRENT_BINARY_DIR}/ranks
                 --mpirun "${MPIEXEC_EXECUTABLE};--allow-run-as-root;--oversubscribe")
set_tests_properties(lammps_ranks_np1_np2 PROPERTIES TIMEOUT 600)

# The harness's collide impacts (P3 on P3 and P3 on the wall at 30 degrees) in LAMMPS: the maximum
# normal force, both restitution coefficients and the rebound spin to relative 1e-10.
add_test(NAME lammps_collide
         COMMAND Python3::Interpreter ${HM_DIR}/collide.py --lmp ${HM_LMP} --harness ${HM_HARNESS}
                 --deck ${HM_DIR}/collide.lmp --out ${CMAKE_CURRENT_BINARY_DIR}/collide)
set_tests_properties(lammps_collide PROPERTIES TIMEOUT 120)

# A harness settled bed of P3 (seed 2) exported with --export-lammps and run N steps in both codes on
# 2 ranks: kinetic energy, contact counts, every body's state. CI uses 150 bodies in a 40 mm box (the
# build takes about a minute); the 1,000-body bed of the issue (0.1 m box) was compared by hand, 10,000
# steps: docs/lammps.md. The bed is built once by the harness and cached in bed_cache/ by its inputs;
# the fixture test builds it so that the comparison itself stays short.
set(HM_BED_CACHE ${CMAKE_CURRENT_BINARY_DIR}/bed_cache)
add_test(NAME lammps_bed_prepare
         COMMAND ${HM_HARNESS} bench bed --shape P3 --particles 150 --box 0.04 --seed 2 --steps 1 --json --cache ${HM_BED_CACHE})
set_tests_properties(lammps_bed_prepare PROPERTIES TIMEOUT 1800 FIXTURES_SETUP lammps_bed)
add_test(NAME lammps_bed_harness_np2
         COMMAND Python3::Interpreter ${HM_DIR}/bed.py --lmp ${HM_LMP} --harness ${HM_HARNESS}
                 --deck ${HM_DIR}/bed_harness.lmp --out ${CMAKE_CURRENT_BINARY_DIR}/bed --cache ${HM_BED_CACHE}
                 --particles 150 --box 0.04 --seed 2 --steps 2000
                 --mpirun "${MPIEXEC_EXECUTABLE};--allow-run-as-root;--oversubscribe;-np;2")
set_tests_properties(lammps_bed_harness_np2 PROPERTIES TIMEOUT 300 FIXTURES_REQUIRED lammps_bed)

# lammps/examples/bed10k.lmp (10,000 ellipsoids) on two ranks for 1,000 steps: its dumps are the
# text formats OVITO and ParaView read (columns, atom count, unit quaternions, semi-axes).
add_test(NAME lammps_bed10k_dump_np2
         COMMAND Python3::Interpreter ${HM_DIR}/dump_check.py --lmp ${HM_LMP}
                 --deck ${PROJECT_SOURCE_DIR}/lammps/examples/bed10k.lmp --out ${CMAKE_CURRENT_BINARY_DIR}/bed10k
                 --steps 1000 --mpirun "${MPIEXEC_EXECUTABLE};--allow-run-as-root;--oversubscribe;-np;2")
set_tests_properties(lammps_bed10k_dump_np2 PROPERTIES TIMEOUT 300)

# Decks that would run silently wrong stop with an ERROR that says why (a never-set orientation
# under another pair style, a wall at -inf, a quaternion of norm 1e-320); each mended deck runs.
add_test(NAME lammps_refusals
         COMMAND Python3::Interpreter ${HM_DIR}/refusals.py --lmp ${HM_LMP} --out ${CMAKE_CURRENT_BINARY_DIR}/refusals)
set_tests_properties(lammps_refusals PROPERTIES TIMEOUT 120)

# fix hertzmorph/nve and fix hertzmorph/wall before pair_style hertzmorph, with no explicit fix
# HERTZMORPH_ATOM, fresh and after read_restart (both exited 139): each runs to the same bits as the
# usual order's uninterrupted run.
add_test(NAME lammps_command_order
         COMMAND Python3::Interpreter ${HM_DIR}/command_order.py --lmp ${HM_LMP} --out ${CMAKE_CURRENT_BINARY_DIR}/command_order)
set_tests_properties(lammps_command_order PROPERTIES TIMEOUT 120)

# Pouring: lammps/examples/pour_settle_shear.lmp at 60 P3 on 1 and 2 ranks (pour.py says what is checked).
add_test(NAME lammps_pour_settle_shear
         COMMAND Python3::Interpreter ${HM_DIR}/pour.py --lmp ${HM_LMP} --deck ${PROJECT_SOURCE_DIR}/lammps/examples/pour_settle_shear.lmp
                 --out ${CMAKE_CURRENT_BINARY_DIR}/pour)
add_test(NAME lammps_pour_settle_shear_np2
         COMMAND Python3::Interpreter ${HM_DIR}/pour.py --lmp ${HM_LMP} --deck ${PROJECT_SOURCE_DIR}/lammps/examples/pour_settle_shear.lmp
                 --out ${CMAKE_CURRENT_BINARY_DIR}/pour_np2 --mpirun "${MPIEXEC_EXECUTABLE};--allow-run-as-root;--oversubscribe;-np;2")
set_tests_properties(lammps_pour_settle_shear lammps_pour_settle_shear_np2 PROPERTIES TIMEOUT 400)

# Restarts with walls: a moving wall continues where it was (the uninterrupted run's bits), a wall
# given at another point or under another ID is named by a WARNING.
add_test(NAME lammps_restart_walls
         COMMAND Python3::Interpreter ${HM_DIR}/restart_wall.py --lmp ${HM_LMP} --out ${CMAKE_CURRENT_BINARY_DIR}/restart_wall)
set_tests_properties(lammps_restart_walls PROPERTIES TIMEOUT 120)

# Scripting from Python: Debian's interpreter (not a python3 earlier on PATH) with python3-lammps
# (scripts/install-deps.sh) runs a deck through lammps/examples/run_deck.py, on 1 and 2 ranks, to
# the bits of hertzmorph-lmp.
set(HM_DEBIAN_PYTHON /usr/bin/python3)
execute_process(COMMAND ${HM_DEBIAN_PYTHON} -c "import lammps" RESULT_VARIABLE hm_python_lammps OUTPUT_QUIET ERROR_QUIET)
if(hm_python_lammps EQUAL 0)
  foreach(ranks 1 2)
    add_test(NAME lammps_python_driver_np${ranks}
             COMMAND Python3::Interpreter ${HM_DIR}/python_driver.py --lmp ${HM_LMP} --python ${HM_DEBIAN_PYTHON}
                     --example ${PROJECT_SOURCE_DIR}/lammps/examples/run_deck.py --lib ${CMAKE_BINARY_DIR}/lib
                     --out ${CMAKE_CURRENT_BINARY_DIR}/python_np${ranks}
                     --mpirun "${MPIEXEC_EXECUTABLE};--allow-run-as-root;--oversubscribe;-np;${ranks}")
    set_tests_properties(lammps_python_driver_np${ranks} PROPERTIES TIMEOUT 120)
  endforeach()
else()
  message(STATUS "hertzmorph: ${HM_DEBIAN_PYTHON} cannot import lammps (apt-get install python3-lammps): "
                 "the lammps_python_driver tests are not added")
endif()

# `clear` keeps the styles: two stages and a three-pass loop, each pass in a fresh run's bits.
add_test(NAME lammps_clear_keeps_styles
         COMMAND Python3::Interpreter ${HM_DIR}/clear.py --lmp ${HM_LMP} --out ${CMAKE_CURRENT_BINARY_DIR}/clear)
set_tests_properties(lammps_clear_keeps_styles PROPERTIES TIMEOUT 120)

# compute hertzmorph/energy against the energy balance of three colliding spheres on a floor.
add_test(NAME lammps_energy_balance
         COMMAND Python3::Interpreter ${HM_DIR}/energy.py --lmp ${HM_LMP} --out ${CMAKE_CURRENT_BINARY_DIR}/energy)
set_tests_properties(lammps_energy_balance PROPERTIES TIMEOUT 120)

# single(): compute pair/local's energy, force and p1..p9 against the Hertz force by hand, 1 and 2 ranks.
add_test(NAME lammps_pair_local_single
         COMMAND Python3::Interpreter ${HM_DIR}/pair_local.py --lmp ${HM_LMP} --out ${CMAKE_CURRENT_BINARY_DIR}/pair_local
                 --mpirun "${MPIEXEC_EXECUTABLE};--allow-run-as-root;--oversubscribe")
set_tests_properties(lammps_pair_local_single PROPERTIES TIMEOUT 120)

# Every test runs with HERTZMORPH_TEST_ENVIRONMENT (the top-level CMakeLists.txt says why).
get_property(hertzmorph_lammps_tests DIRECTORY PROPERTY TESTS)
set_property(TEST ${hertzmorph_lammps_tests} APPEND PROPERTY ENVIRONMENT "${HERTZMORPH_TEST_ENVIRONMENT}")

# The periodic triaxial deck: lammps/examples/triaxial_periodic.lmp shears the harness's own 120-P3
# sample to 2 % on 1 and 2 ranks (triaxial.py says what is checked).
add_test(NAME lammps_triaxial_periodic
         COMMAND Python3::Interpreter ${HM_DIR}/triaxial.py --lmp ${HM_LMP} --harness ${HM_HARNESS}
                 --deck ${PROJECT_SOURCE_DIR}/lammps/examples/triaxial_periodic.lmp --out ${CMAKE_CURRENT_BINARY_DIR}/triaxial
                 --mpirun "${MPIEXEC_EXECUTABLE};--allow-run-as-root;--oversubscribe")
set_tests_properties(lammps_triaxial_periodic PROPERTIES TIMEOUT 300)
