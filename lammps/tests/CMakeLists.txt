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
