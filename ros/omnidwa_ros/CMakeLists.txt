# omnidwa_ros: the ROS 1 nodes (docs/ros.md). Plain CMake inside omnidwa's build (no catkin):
#   -DOMNIDWA_BUILD_ROS=ON  ->  nodes omnidwa_planner, omnidwa_sim (target omnidwa_ros_nodes builds both)
# The C++17 boundary: omnidwa_ros_bridge (C++20) links omnidwa privately and exposes
# include/omnidwa_ros/bridge.hpp (C++17-clean); the nodes are C++17 and include ROS.
# Messages are generated with gencpp / genpy, the weights' dynamic_reconfigure header with
# cfg/Weights.cfg. The build tree gets a package folder ros/pkg/omnidwa_ros (package.xml,
# launch/, test/, rviz/ linked to the sources, bin/ with the nodes) that ROS tools find
# through ROS_PACKAGE_PATH: `source build/ros/setup.sh` (or `build/ros/run CMD...`).
if(NOT OMNIDWA_BUILD_SIM)
  message(FATAL_ERROR "OMNIDWA_BUILD_ROS needs OMNIDWA_BUILD_SIM (the planner node reads scenario files, the sim node is the simulator)")
endif()
find_package(PkgConfig REQUIRED)
pkg_check_modules(ROS REQUIRED IMPORTED_TARGET roscpp tf2_ros dynamic_reconfigure)
set(OMNIDWA_ROS_PYTHON /usr/bin/python3 CACHE FILEPATH "Python for ROS's generators (Debian's own: it imports genmsg)")
if(NOT EXISTS /usr/lib/gencpp/gen_cpp.py OR NOT EXISTS /usr/lib/genpy/genmsg_py.py)
  message(FATAL_ERROR "gencpp / genpy not found: scripts/install-deps.sh --ros")
endif()

set(pkg omnidwa_ros)
set(stage ${PROJECT_BINARY_DIR}/ros/pkg/${pkg})      # the package as ROS tools see it
set(gen_include ${PROJECT_BINARY_DIR}/ros/include)   # generated C++ headers (omnidwa_ros/*.h)
set(gen_python ${PROJECT_BINARY_DIR}/ros/python)     # generated Python modules (omnidwa_ros.msg)
file(MAKE_DIRECTORY ${stage} ${stage}/bin ${gen_include}/${pkg} ${gen_python}/${pkg})

set(msg_includes
  -I ${pkg}:${CMAKE_CURRENT_SOURCE_DIR}/msg
  -I std_msgs:/usr/share/std_msgs/msg
  -I geometry_msgs:/usr/share/geometry_msgs/msg
  -I nav_msgs:/usr/share/nav_msgs/msg)
set(msgs Threat ThreatArray PlannerStatus SimStatus)
set(srvs SetPath)
set(gen_headers)
set(gen_py)
foreach(m IN LISTS msgs)
  set(src ${CMAKE_CURRENT_SOURCE_DIR}/msg/${m}.msg)
  add_custom_command(OUTPUT ${gen_include}/${pkg}/${m}.h
    COMMAND ${OMNIDWA_ROS_PYTHON} /usr/lib/gencpp/gen_cpp.py ${src} -p ${pkg} -o ${gen_include}/${pkg} -e /usr/share/gencpp ${msg_includes}
    DEPENDS ${src} ${CMAKE_CURRENT_SOURCE_DIR}/msg/Threat.msg COMMENT "gencpp ${m}.msg" VERBATIM)
  add_custom_command(OUTPUT ${gen_python}/${pkg}/msg/_${m}.py
    COMMAND ${OMNIDWA_ROS_PYTHON} /usr/lib/genpy/genmsg_py.py ${src} -p ${pkg} -o ${gen_python}/${pkg}/msg ${msg_includes}
    DEPENDS ${src} ${CMAKE_CURRENT_SOURCE_DIR}/msg/Threat.msg COMMENT "genpy ${m}.msg" VERBATIM)
  list(APPEND gen_headers ${gen_include}/${pkg}/${m}.h)
  list(APPEND gen_py ${gen_python}/${pkg}/msg/_${m}.py)
endforeach()
foreach(s IN LISTS srvs)
  set(src ${CMAKE_CURRENT_SOURCE_DIR}/srv/${s}.srv)
  add_custom_command(OUTPUT ${gen_include}/${pkg}/${s}.h ${gen_include}/${pkg}/${s}Request.h ${gen_include}/${pkg}/${s}Response.h
    COMMAND ${OMNIDWA_ROS_PYTHON} /usr/lib/gencpp/gen_cpp.py ${src} -p ${pkg} -o ${gen_include}/${pkg} -e /usr/share/gencpp ${msg_includes}
    DEPENDS ${src} COMMENT "gencpp ${s}.srv" VERBATIM)
  add_custom_command(OUTPUT ${gen_python}/${pkg}/srv/_${s}.py
    COMMAND ${OMNIDWA_ROS_PYTHON} /usr/lib/genpy/gensrv_py.py ${src} -p ${pkg} -o ${gen_python}/${pkg}/srv ${msg_includes}
    DEPENDS ${src} COMMENT "genpy ${s}.srv" VERBATIM)
  list(APPEND gen_headers ${gen_include}/${pkg}/${s}.h)
  list(APPEND gen_py ${gen_python}/${pkg}/srv/_${s}.py)
endforeach()
# __init__.py of the Python package and its msg/ and srv/ modules
add_custom_command(OUTPUT ${gen_python}/${pkg}/msg/__init__.py ${gen_python}/${pkg}/srv/__init__.py
  COMMAND ${OMNIDWA_ROS_PYTHON} /usr/lib/genpy/genmsg_py.py --initpy -p ${pkg} -o ${gen_python}/${pkg}/msg
  COMMAND ${OMNIDWA_ROS_PYTHON} /usr/lib/genpy/gensrv_py.py --initpy -p ${pkg} -o ${gen_python}/${pkg}/srv
  DEPENDS ${gen_py} COMMENT "genpy __init__.py" VERBATIM)
file(WRITE ${gen_python}/${pkg}/__init__.py "")
# dynamic_reconfigure: WeightsConfig.h (C++) and cfg/WeightsConfig.py
set(cfg ${CMAKE_CURRENT_SOURCE_DIR}/cfg/Weights.cfg)
add_custom_command(OUTPUT ${gen_include}/${pkg}/WeightsConfig.h
  COMMAND ${OMNIDWA_ROS_PYTHON} ${cfg} /usr/share/dynamic_reconfigure ${PROJECT_BINARY_DIR}/ros/cfg ${gen_include}/${pkg} ${gen_python}/${pkg}
  DEPENDS ${cfg} COMMENT "dynamic_reconfigure Weights.cfg" VERBATIM)
list(APPEND gen_headers ${gen_include}/${pkg}/WeightsConfig.h)
add_custom_target(omnidwa_ros_messages DEPENDS ${gen_headers} ${gen_python}/${pkg}/msg/__init__.py)

# ---- the C++20 side: links omnidwa, exposes bridge.hpp
add_library(omnidwa_ros_bridge STATIC src/bridge_planner.cpp src/bridge_sim.cpp)
target_include_directories(omnidwa_ros_bridge PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(omnidwa_ros_bridge PRIVATE omnidwa::sim omnidwa::global omnidwa::io omnidwa::core)

# ---- the C++17 nodes
# Targets omnidwa_ros_planner / omnidwa_ros_sim (omnidwa_sim is the simulator library's name);
# the executables are omnidwa_planner / omnidwa_sim.
foreach(short planner sim)
  set(node omnidwa_ros_${short})
  add_executable(${node} src/${short}_node.cpp)
  add_dependencies(${node} omnidwa_ros_messages)
  set_target_properties(${node} PROPERTIES OUTPUT_NAME omnidwa_${short} CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON
    RUNTIME_OUTPUT_DIRECTORY ${stage}/bin)
  target_include_directories(${node} PRIVATE ${gen_include})
  # ROS 1 headers: system headers (their warnings are not ours).
  target_include_directories(${node} SYSTEM PRIVATE ${ROS_INCLUDE_DIRS})
  target_compile_options(${node} PRIVATE -Wno-pedantic)
  target_link_libraries(${node} PRIVATE omnidwa_ros_bridge PkgConfig::ROS)
endforeach()
add_custom_target(omnidwa_ros_nodes DEPENDS omnidwa_ros_planner omnidwa_ros_sim omnidwa_ros_messages)

# ---- the package folder for ROS tools, and the environment to use it
foreach(item package.xml launch test rviz)
  file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/${item} ${stage}/${item} SYMBOLIC)
endforeach()
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/scenarios ${stage}/scenarios SYMBOLIC)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/vehicles ${stage}/vehicles SYMBOLIC)
set(OMNIDWA_ROS_BIN ${PROJECT_BINARY_DIR}/bin)
configure_file(setup.sh.in ${PROJECT_BINARY_DIR}/ros/setup.sh @ONLY)
configure_file(run.in ${PROJECT_BINARY_DIR}/ros/run @ONLY FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)

# ---- rostests (ctest label "ros"): each starts its own master through rostest
if(OMNIDWA_BUILD_TESTS)
  foreach(t default_flight threat_evasion boundary_faults)
    add_test(NAME ros.${t} COMMAND ${PROJECT_BINARY_DIR}/ros/run rostest ${pkg} ${t}.test)
    set_tests_properties(ros.${t} PROPERTIES LABELS ros TIMEOUT 600 RESOURCE_LOCK ros_cpu)
  endforeach()
endif()
