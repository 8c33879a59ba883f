# Browser tests of the HTML report (tests/report/*.mjs): headless Chromium
# (Debian's /usr/bin/chromium) driven by playwright-core from report/node_modules.
# Each test runs the real snakesim binary, opens the report it wrote and checks
# it; screenshots go to ${CMAKE_BINARY_DIR}/report_screenshots/ for people to
# look at. Browser tests take a lock so that only one Chromium runs at a time.
find_program(SNAKESIM_NODE NAMES node nodejs)
if(NOT SNAKESIM_NODE)
  message(WARNING "node not found: the report browser tests are not registered (run scripts/setup.sh)")
  return()
endif()

set(SNAKESIM_REPORT_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/report)
set(SNAKESIM_REPORT_WORK ${CMAKE_CURRENT_BINARY_DIR}/report_work)
set(SNAKESIM_REPORT_SHOTS ${CMAKE_BINARY_DIR}/report_screenshots)
set(SNAKESIM_REPORT_DEMO experiments/demo_serpentine_002.yaml)

# snakesim_report_test(NAME SCRIPT TIMEOUT_S ARGS...)
function(snakesim_report_test name script timeout)
  add_test(NAME ${name}
    COMMAND ${SNAKESIM_NODE} ${SNAKESIM_REPORT_TESTS}/${script}
            --snakesim $<TARGET_FILE:snakesim> --work ${SNAKESIM_REPORT_WORK}
            --shots ${SNAKESIM_REPORT_SHOTS} ${ARGN}
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES TIMEOUT ${timeout} RESOURCE_LOCK snakesim_chromium LABELS report)
endfunction()

# A ground run (top view), written with `run --report`.
snakesim_report_test(report_ground run_report_test.mjs 600
  --name ground -- run ${SNAKESIM_REPORT_DEMO} --set run.duration=3 --report)
# A vertical-plane run (side view): the demo snake dropped in the vertical plane.
snakesim_report_test(report_vertical run_report_test.mjs 600
  --name vertical -- run ${SNAKESIM_REPORT_DEMO} --set run.duration=1.5 --set robot.plane=vertical
  "--set=environment.ground={model: none}" --report)
# A vertical-plane run on terrain (paper 000's stair, contact forces, spring torques).
snakesim_report_test(report_stair run_report_test.mjs 600
  --name stair -- run experiments/paper000_stair.yaml --set run.duration=4 --report)
# A run that diverges says so on top and shows what it computed: joint gains
# past RK4's stability limit at dt = 1e-4 s (sqrt(kp) dt > 2.78) blow up within
# 0.1 s (RK4 forced: the demo's Dormand-Prince shrinks its steps and
# completes). Should the scenario stop diverging, the test marks a copy of
# the --else run not completed instead (and says so in its output).
snakesim_report_test(report_diverged run_report_test.mjs 600
  --name diverged --diverge -- run ${SNAKESIM_REPORT_DEMO} --set run.duration=3 --set controller.kp=8.1e8
  --set integrator.method=rk4 --set output.rate=1000
  --else run ${SNAKESIM_REPORT_DEMO} --set run.duration=2)
# Sweeps: one parameter; two parameters (heat maps) with kept cases (links).
snakesim_report_test(report_sweep sweep_report_test.mjs 600
  --name sweep -- sweep ${SNAKESIM_REPORT_DEMO} --set run.duration=2 --grid gait.alpha=0.3:0.7:0.2)
snakesim_report_test(report_sweep_grid sweep_report_test.mjs 600
  --name sweep_grid -- sweep ${SNAKESIM_REPORT_DEMO} --grid gait.alpha=0.3:0.7:0.2 --grid run.duration=1:2:1
  --keep-cases)
# Studies: a Taguchi design of three 3-level factors on L9(3^4) (one column
# left for the error, so the ANOVA has F and p), 1 s runs; a golden-section
# search; a COBYLA optimisation with a constraint.
snakesim_report_test(report_taguchi study_report_test.mjs 600
  --name taguchi -- taguchi ${SNAKESIM_REPORT_DEMO} --factor gait.alpha=0.3,0.45,0.6 --factor gait.K_n=1,1.5,2
  --factor robot.link_length=0.08,0.1,0.12 --response energy_per_distance_J_per_m --goal smaller
  --set run.duration=1 --jobs 2)
# A saturated Taguchi design (three 2-level factors on L4: no error DF): F and p
# "not available"; the same with one factor pooled into the error (--pool).
snakesim_report_test(report_taguchi_saturated study_report_test.mjs 600
  --name taguchi_saturated -- taguchi ${SNAKESIM_REPORT_DEMO} --factor gait.alpha=0.3,0.6 --factor gait.K_n=1,2
  --factor robot.link_length=0.08,0.12 --response energy_per_distance_J_per_m --goal smaller
  --set run.duration=1 --jobs 2)
snakesim_report_test(report_taguchi_pooled study_report_test.mjs 600
  --name taguchi_pooled -- taguchi ${SNAKESIM_REPORT_DEMO} --factor gait.alpha=0.3,0.6 --factor gait.K_n=1,2
  --factor robot.link_length=0.08,0.12 --response energy_per_distance_J_per_m --goal smaller
  --set run.duration=1 --jobs 2 --pool robot.link_length)
snakesim_report_test(report_search study_report_test.mjs 600
  --name search -- search ${SNAKESIM_REPORT_DEMO} --key gait.alpha --bracket 0.2,1.2 --tol 0.1
  --maximise forward_velocity_m_per_s --set run.duration=1)
snakesim_report_test(report_optimise study_report_test.mjs 600
  --name optimise -- optimise ${SNAKESIM_REPORT_DEMO} --method cobyla --key gait.alpha=0.2:1.0
  --key gait.speed=0.08:0.24 --minimise energy_per_distance_J_per_m --constraint forward_velocity_m_per_s>=0.02
  --budget 8 --set run.duration=1)
# Synthetic outputs: 2 and 200 links, terrain, contacts, springs, current, lean columns.
snakesim_report_test(report_variants fixture_report_test.mjs 900 --group variants)
# A 60 s run stored at 1e-4 s: report under 20 MB, peaks kept, first-frame time printed.
snakesim_report_test(report_large fixture_report_test.mjs 900 --group large)
# A muscle run (paper 003): every muscle drawn between its attachment points, coloured by pressure.
snakesim_report_test(report_muscle muscle_report_test.mjs 600
  --name muscle -- run experiments/paper003_locomotion.yaml --set run.duration=3 --report)
# A convergence study (tests/report/convergence_report_test.mjs writes its scenario): diverging rungs, the cheapest marked.
snakesim_report_test(report_convergence convergence_report_test.mjs 300 --name convergence)
