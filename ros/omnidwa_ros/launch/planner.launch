<!-- omnidwa_planner alone, for a real vehicle (docs/ros.md "With a real vehicle").
     roslaunch omnidwa_ros planner.launch scenario:=/path/to/my_vehicle_setup.yaml odometry:=/mavros/odometry/in ...
     The scenario file gives the vehicle, planner, weights, perception and evasion blocks and
     the static map (world.known_meshes); its path is used only with use_scenario_path:=true. -->
<launch>
  <arg name="scenario" default="$(find omnidwa_ros)/scenarios/default.yaml"/>
  <arg name="overrides" default="[]"/>
  <arg name="use_sim_time" default="false"/>
  <arg name="cycle_trigger" default="timer"/>
  <arg name="use_scenario_path" default="false"/>
  <arg name="world_frame" default="world"/>
  <arg name="body_frame" default="base_link"/>
  <arg name="odom_twist_in_world" default="false"/>
  <arg name="odometry" default="odometry"/>
  <arg name="path" default="path"/>
  <arg name="cloud" default="cloud"/>
  <arg name="threats" default="threats"/>
  <arg name="cmd_twist" default="cmd_twist"/>
  <arg name="sync_threats" default="false"/>
  <arg name="drop_nan_points" default="false"/>
  <param name="/use_sim_time" value="$(arg use_sim_time)"/>
  <node pkg="omnidwa_ros" type="omnidwa_planner" name="omnidwa_planner" output="screen" required="true">
    <param name="scenario" value="$(arg scenario)"/>
    <rosparam param="overrides" subst_value="true">$(arg overrides)</rosparam>
    <param name="cycle_trigger" value="$(arg cycle_trigger)"/>
    <param name="use_scenario_path" value="$(arg use_scenario_path)"/>
    <param name="world_frame" value="$(arg world_frame)"/>
    <param name="body_frame" value="$(arg body_frame)"/>
    <param name="odom_twist_in_world" value="$(arg odom_twist_in_world)"/>
    <param name="odom_timeout_s" value="0.5"/>
    <param name="cloud_max_age_s" value="0.5"/>
    <param name="sync_threats" value="$(arg sync_threats)"/>
    <param name="drop_nan_points" value="$(arg drop_nan_points)"/>
    <remap from="odometry" to="$(arg odometry)"/>
    <remap from="path" to="$(arg path)"/>
    <remap from="cloud" to="$(arg cloud)"/>
    <remap from="threats" to="$(arg threats)"/>
    <remap from="cmd_twist" to="$(arg cmd_twist)"/>
  </node>
</launch>
