# catkin build description, for users who build objsearch_msgs inside a catkin workspace.
# objsearch itself does not run CMake: rosrust generates the Rust types from msg/ and srv/ at cargo build time
# (ROSRUST_MSG_PATH, see .cargo/config.toml) and `make build` runs genpy for the Python classes.
cmake_minimum_required(VERSION 3.0.2)
project(objsearch_msgs)

find_package(catkin REQUIRED COMPONENTS message_generation std_msgs geometry_msgs sensor_msgs nav_msgs)

add_message_files(FILES
  Detection.msg
  DetectionArray.msg
  ObjectBelief.msg
  BeliefArray.msg
  TeamBelief.msg
  GoalReport.msg
  SearchResult.msg
)
add_service_files(FILES
  GetRoomPrior.srv
  MoveObject.srv
  SaveOctomap.srv
  SetDoor.srv
)
generate_messages(DEPENDENCIES std_msgs geometry_msgs sensor_msgs nav_msgs)

catkin_package(CATKIN_DEPENDS message_runtime std_msgs geometry_msgs sensor_msgs nav_msgs)
