# The planning layer: discrete planners over the agent's state space (MDP on the learned model,
# shortest path on the graph of intended goals) and OMPL's PRM and RRTConnect over a box of joint
# angles (their shared wiring in ompl_box.*).
# Knows nothing of the robot; the robot-specific validity check comes in through
# ConfigurationValidity (geometric_planner.h).
find_package(ompl REQUIRED)

add_library(curious_planning
  planner.cc
  ompl_box.cc
  prm_planner.cc
  rrt_connect_planner.cc
  target_plan.cc
)
target_include_directories(curious_planning PUBLIC ${CMAKE_SOURCE_DIR}/src)
# OMPL stays out of the public headers, so its include paths are private; SYSTEM keeps its
# headers' warnings out of ours.
target_include_directories(curious_planning SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(curious_planning PUBLIC curious_agent PRIVATE ${OMPL_LIBRARIES})
