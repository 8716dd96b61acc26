set(MAXLOAD_SCENES_DIR "${PROJECT_SOURCE_DIR}/scenes")
# The third-party URDFs the importer is tested against live beside the project, not in it
# (../shared/robots/README.md); the tests that read them are skipped, saying so, without it.
set(MAXLOAD_SHARED_ROBOTS_DIR "${PROJECT_SOURCE_DIR}/../shared/robots")

# The engine's and the CLI's suites on CoreTest.h, with no Qt: built in the headless build too.
function(maxload_core_test name)
    add_executable(${name} ${name}.cpp)
    target_link_libraries(${name} PRIVATE maxload_core)
    target_compile_definitions(${name} PRIVATE MAXLOAD_SCENES_DIR="${MAXLOAD_SCENES_DIR}"
                                                MAXLOAD_SHARED_ROBOTS_DIR="${MAXLOAD_SHARED_ROBOTS_DIR}")
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES TIMEOUT 300)
endfunction()

maxload_core_test(tst_coretest)
maxload_core_test(tst_kinematics)
maxload_core_test(tst_ilp)
maxload_core_test(tst_constraints)
maxload_core_test(tst_dynamics)
maxload_core_test(tst_wheeled)
maxload_core_test(tst_execution)
maxload_core_test(tst_geometry)
maxload_core_test(tst_lp)
maxload_core_test(tst_scene)
maxload_core_test(tst_urdf)
maxload_core_test(tst_meshes)
maxload_core_test(tst_refine)
target_link_libraries(tst_urdf PRIVATE urdfdom::urdfdom_model) # its Lagrangian reads the URDF itself
maxload_core_test(tst_cli)
target_compile_definitions(tst_cli PRIVATE MAXLOAD_CLI="$<TARGET_FILE:maxload-cli>")
# the JointTrajectory YAML read back by a YAML parser (Debian: libyaml-cpp-dev)
find_package(yaml-cpp REQUIRED)
target_link_libraries(tst_cli PRIVATE yaml-cpp)
add_dependencies(tst_cli maxload-cli)

# The desktop's QtTest suites (widgets offscreen, Qt 3D under Xvfb), with MAXLOAD_GUI.
if(MAXLOAD_GUI)
    set(CMAKE_AUTOMOC ON)
    function(maxload_test name)
        add_executable(${name} ${name}.cpp)
        target_link_libraries(${name} PRIVATE maxload_core Qt6::Core Qt6::Test)
        target_compile_definitions(${name} PRIVATE MAXLOAD_SCENES_DIR="${MAXLOAD_SCENES_DIR}"
                                                   MAXLOAD_CLI="$<TARGET_FILE:maxload-cli>")
        add_test(NAME ${name} COMMAND ${name})
        set_tests_properties(${name} PROPERTIES TIMEOUT 300 ENVIRONMENT "QT_QPA_PLATFORM=offscreen")
    endfunction()

    maxload_test(tst_gui)
    target_link_libraries(tst_gui PRIVATE maxload_widgets)
    # Qt 3D needs OpenGL: under Xvfb with Mesa's software renderer, not the offscreen platform.
    add_executable(tst_robotview tst_robotview.cpp)
    target_link_libraries(tst_robotview PRIVATE maxload_widgets Qt6::Test)
    target_compile_definitions(tst_robotview PRIVATE MAXLOAD_SCENES_DIR="${MAXLOAD_SCENES_DIR}")
    add_test(NAME tst_robotview COMMAND xvfb-run -a -s "-screen 0 1280x800x24" $<TARGET_FILE:tst_robotview>)
    set_tests_properties(tst_robotview PROPERTIES TIMEOUT 300 ENVIRONMENT "LIBGL_ALWAYS_SOFTWARE=1")
    # the first start on a laptop's and a desktop's screen: the robot in view beside the charts
    foreach(screen 1366x768 1920x1080)
        add_test(NAME tst_robotview_${screen}
                 COMMAND xvfb-run -a -s "-screen 0 ${screen}x24" $<TARGET_FILE:tst_robotview>
                         firstStartShowsTheRobot)
        set_tests_properties(tst_robotview_${screen} PROPERTIES TIMEOUT 120
                             ENVIRONMENT "LIBGL_ALWAYS_SOFTWARE=1")
    endforeach()
    add_dependencies(tst_gui maxload-cli maxload)
    target_compile_definitions(tst_gui PRIVATE MAXLOAD_APP="$<TARGET_FILE:maxload>"
                                               MAXLOAD_VERSION="${PROJECT_VERSION}")
    # the window conventions on a 1366x768 laptop screen (the offscreen platform's default
    # screen is 800x800): the first-start size, the motors editor without scrolling
    add_test(NAME tst_gui_1366x768 COMMAND tst_gui firstStartFitsTheScreen motorEditorFitsTheDock
                                            obstacleEditorFitsTheDock editorsFitTheDock
                                            chartsReadWell)
    set_tests_properties(tst_gui_1366x768 PROPERTIES TIMEOUT 120 ENVIRONMENT
        "QT_QPA_PLATFORM=offscreen:configfile=${CMAKE_CURRENT_SOURCE_DIR}/screen-1366x768.json")
    # and the smallest screen the window is made for: 1024x768 (its minimum width is below)
    add_test(NAME tst_gui_1024x768 COMMAND tst_gui firstStartFitsTheScreen)
    set_tests_properties(tst_gui_1024x768 PROPERTIES TIMEOUT 120 ENVIRONMENT
        "QT_QPA_PLATFORM=offscreen:configfile=${CMAKE_CURRENT_SOURCE_DIR}/screen-1024x768.json")
endif()

# Batch-mode instance tests in the manner of HiGHS's check/: run the CLI on a scene file and
# match what it prints.
# The bundled scene with the engineering defaults: a plan a controller can execute.
add_test(NAME cli_default_scene_executable
         COMMAND maxload-cli solve ${MAXLOAD_SCENES_DIR}/puma_tracked.json --quiet)
set_tests_properties(cli_default_scene_executable PROPERTIES
    PASS_REGULAR_EXPRESSION "transcription: trapezoidal, torque reserve 5 %.*result: converged.*m_L = 3\\.08[0-9]+ kg.*trapezoidal defect [0-9.]+e-1[0-9].*torque reversals [^:]*: [0-4][ ;].*closed loop [^\n]*: executable\n +tool within [0-4]\\.[0-9]+ mm of the plan[^\n]*, [0-1]\\.[0-9]+ mm from the goal"
    TIMEOUT 120)
# The paper's method exactly: today's 3.4651 kg, which a controller cannot execute.
add_test(NAME cli_paper_method_not_executable
         COMMAND maxload-cli solve ${MAXLOAD_SCENES_DIR}/puma_tracked_paper.json --quiet)
set_tests_properties(cli_paper_method_not_executable PROPERTIES
    PASS_REGULAR_EXPRESSION "transcription: euler, torque reserve 0 %.*result: converged.*m_L = 3\\.465[0-9]+ kg.*closed loop [^\n]*: NOT executable"
    TIMEOUT 120)
add_test(NAME cli_elbow_switch_is_infeasible
         COMMAND maxload-cli solve ${MAXLOAD_SCENES_DIR}/puma_tracked.json --quiet
                 --set task.limit_prescribed_torque=true)
set_tests_properties(cli_elbow_switch_is_infeasible PROPERTIES
    PASS_REGULAR_EXPRESSION "infeasible even at m_L = 0: theta2 needs" TIMEOUT 120)
add_test(NAME cli_bad_value_names_field
         COMMAND maxload-cli solve ${MAXLOAD_SCENES_DIR}/puma_tracked.json --set joints.theta1.motor.K1=-3)
set_tests_properties(cli_bad_value_names_field PROPERTIES
    PASS_REGULAR_EXPRESSION "/joints/1/motor/K1: stall torque K1 must be > 0" TIMEOUT 60)
add_test(NAME cli_sweep_duration
         COMMAND maxload-cli sweep ${MAXLOAD_SCENES_DIR}/puma_tracked_paper.json --param task.duration
                 --from 2.4 --to 3.0 --steps 3 --jobs 2 --quiet)
set_tests_properties(cli_sweep_duration PROPERTIES
    PASS_REGULAR_EXPRESSION "2.4  converged +3.46[0-9]+.*sweep: 3 points in [0-9.]+ s with 2 job\\(s\\); 0 not converged"
    TIMEOUT 120)
# The reserve sweep of docs/method.md: the table shows the closed-loop verdict of each point.
add_test(NAME cli_sweep_torque_reserve
         COMMAND maxload-cli sweep ${MAXLOAD_SCENES_DIR}/puma_tracked.json --param task.torque_reserve
                 --from 0 --to 0.1 --steps 3 --jobs 2 --quiet)
set_tests_properties(cli_sweep_torque_reserve PROPERTIES
    PASS_REGULAR_EXPRESSION "  0  converged +3\\.42[0-9]+ .*[0-9.]+ NOT\n +0\\.05  converged +3\\.08[0-9]+ .*[0-9.]+ ok\n.*sweep: 3 points"
    TIMEOUT 120)
# A key the scene leaves at its default can be swept (the sweep writes it).
add_test(NAME cli_sweep_defaulted_key_six_joints
         COMMAND maxload-cli sweep ${MAXLOAD_SCENES_DIR}/puma_wrist_planar_base.json --param task.torque_reserve
                 --from 0 --to 0.1 --steps 2 --jobs 2 --quiet)
set_tests_properties(cli_sweep_defaulted_key_six_joints PROPERTIES
    PASS_REGULAR_EXPRESSION "sweep: 2 points in [0-9.]+ s with 2 job\\(s\\); 0 not converged" TIMEOUT 120)
add_test(NAME cli_sweep_bad_parameter
         COMMAND maxload-cli sweep ${MAXLOAD_SCENES_DIR}/puma_tracked.json --param task.name
                 --from 1 --to 2 --steps 3)
set_tests_properties(cli_sweep_bad_parameter PROPERTIES
    PASS_REGULAR_EXPRESSION "/task/name: the scene has no value \"task.name\" to sweep" TIMEOUT 60)
add_test(NAME cli_sweep_unknown_element
         COMMAND maxload-cli sweep ${MAXLOAD_SCENES_DIR}/puma_tracked.json
                 --param joints.elbow.motor.K1 --from 1 --to 2 --steps 3)
set_tests_properties(cli_sweep_unknown_element PROPERTIES
    PASS_REGULAR_EXPRESSION "/joints: --param joints.elbow.motor.K1: has no element named 'elbow'"
    TIMEOUT 60)
# bench --lp-backends: the whole ILP on Clp alone beside the default path.
add_test(NAME cli_bench_lp_backends
         COMMAND maxload-cli bench ${MAXLOAD_SCENES_DIR}/puma_tracked.json --points 50
                 --condensed none --sweep-steps 0 --lp-backends clp)
set_tests_properties(cli_bench_lp_backends PROPERTIES
    PASS_REGULAR_EXPRESSION "4\\) LP backends alone.*\n +50 +clp +converged +3\\.08[0-9]+ +[0-9]+ +0 +[0-9.]+ +[0-9.]+ +[0-9.]+ +[0-9.]+\n"
    TIMEOUT 120)
# Clp's dual simplex as the only LP solver converges on the default scene.
add_test(NAME cli_clp_backend_converges
         COMMAND maxload-cli solve ${MAXLOAD_SCENES_DIR}/puma_tracked.json --quiet
                 --set solver.lp_method=clp)
set_tests_properties(cli_clp_backend_converges PROPERTIES
    PASS_REGULAR_EXPRESSION "result: converged .*m_L = 3\\.08" TIMEOUT 120)
add_test(NAME cli_obstacle_scene_keeps_clearance
         COMMAND maxload-cli solve ${MAXLOAD_SCENES_DIR}/puma_tracked_obstacle.json --quiet)
set_tests_properties(cli_obstacle_scene_keeps_clearance PROPERTIES
    PASS_REGULAR_EXPRESSION "result: converged .*clearance \\(result\\): smallest 0\\.02 m \\([^)]*crate\\) at t = [0-9.]+ s; 0 node\\(s\\) colliding, 0 closer than d_min = 0\\.02 m\n +between the nodes \\(20x grid\\): smallest 0\\.(019[0-9]*|02[0-9]*) m.*clearance \\(initial trajectory\\): smallest -0\\.1 m"
    TIMEOUT 120)
# whatif: +1 % of theta1's K1 re-solved warm in 3 LPs, certified, beside its prediction
add_test(NAME cli_whatif_warm_beside_prediction
         COMMAND maxload-cli whatif ${MAXLOAD_SCENES_DIR}/puma_tracked.json
                 --set joints.theta1.motor.K1=30.3)
set_tests_properties(cli_whatif_warm_beside_prediction PROPERTIES
    PASS_REGULAR_EXPRESSION "as it is: +m_L = 3\\.0849149[0-9]+ kg[^\n]*certified.*change joints\\.theta1\\.motor\\.K1: 30 -> 30\\.3 \\(\\+1 %\\)\n +predicted \\(1st order\\): objective 3\\.1348[0-9]+ kg.*re-solved warm: +m_L = 3\\.1422[0-9]+ kg[^\n]* +[1-5] LPs \\+ refinement[^\n]*: certified"
    TIMEOUT 120)
add_test(NAME cli_whatif_bad_change_names_field
         COMMAND maxload-cli whatif ${MAXLOAD_SCENES_DIR}/puma_tracked.json
                 --set joints.theta1.motor.K1=-3)
set_tests_properties(cli_whatif_bad_change_names_field PROPERTIES
    PASS_REGULAR_EXPRESSION "/joints/1/motor/K1: stall torque K1 must be > 0" TIMEOUT 60)
add_test(NAME cli_six_joint_scene_converges
         COMMAND maxload-cli solve ${MAXLOAD_SCENES_DIR}/puma_wrist_planar_base.json --quiet)
set_tests_properties(cli_six_joint_scene_converges PROPERTIES
    PASS_REGULAR_EXPRESSION "result: converged .*m_L = 2\\.7[0-9]+ kg.*closed loop [^\n]*: executable" TIMEOUT 120)

# Desktop integration files validate (desktop-file-utils, appstream).
find_program(DESKTOP_FILE_VALIDATE desktop-file-validate)
find_program(APPSTREAMCLI appstreamcli)
if(DESKTOP_FILE_VALIDATE AND MAXLOAD_GUI)
    add_test(NAME packaging_desktop_file
             COMMAND ${DESKTOP_FILE_VALIDATE} ${PROJECT_SOURCE_DIR}/packaging/org.maxload.MaxLoad.desktop)
endif()
# The fuzz smoke run: the libFuzzer targets of fuzz/ (clang, ASan + UBSan), 60 s each after the
# regressions in fuzz/regressions/; skipped (77) where clang or libFuzzer is not installed.
add_test(NAME fuzz_smoke
         COMMAND ${PROJECT_SOURCE_DIR}/tools/fuzz.sh --time 60 --build-dir ${CMAKE_BINARY_DIR}/fuzz)
set_tests_properties(fuzz_smoke PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
if(APPSTREAMCLI AND MAXLOAD_GUI)
    add_test(NAME packaging_metainfo
             COMMAND ${APPSTREAMCLI} validate --no-net ${PROJECT_SOURCE_DIR}/packaging/org.maxload.MaxLoad.metainfo.xml)
endif()

# The figures the README and docs/ quote from runs agree with a fresh run, as printed
# (tools/doc-figures: the fast ones here; the slow ones, written by hand with --slow, carry
# their date). A changed result fails this until `tools/doc-figures --cli ... --write` is run.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
    add_test(NAME doc_figures
             COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/doc-figures
                     --cli $<TARGET_FILE:maxload-cli> --check)
    set_tests_properties(doc_figures PROPERTIES TIMEOUT 300)
else()
    message(WARNING "python3 not found: the doc_figures check is left out")
endif()

# The Debian package's copyright file names every library the programs link.
find_program(READELF readelf)
if(READELF)
    set(MAXLOAD_PROGRAMS $<TARGET_FILE:maxload-cli>)
    if(MAXLOAD_GUI)
        list(APPEND MAXLOAD_PROGRAMS $<TARGET_FILE:maxload>)
    endif()
    add_test(NAME packaging_copyright
             COMMAND ${PROJECT_SOURCE_DIR}/tools/check-copyright.sh ${MAXLOAD_PROGRAMS})
endif()
