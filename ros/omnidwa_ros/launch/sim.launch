<!-- The whole loop through ROS, no Gazebo: omnidwa_sim (simulated time on /clock, lockstep)
     + omnidwa_planner on a scenario, optionally rviz.
     roslaunch omnidwa_ros sim.launch [scenario:=...] [rviz:=true] [real_time_factor:=1.0] -->
<launch>
  <arg name="scenario" default="$(find omnidwa_ros)/scenarios/default.yaml"/>
  <arg name="overrides" default="[]"/>
  <arg name="rviz" default="false"/>
  <arg name="real_time_factor" default="1.0"/>
  <arg name="lockstep" default="true"/>
  <!-- lockstep:=false cycle_trigger:=timer flies like a real vehicle: the planner on its timer,
       the sim free-running at real_time_factor (results then depend on timing) -->
  <arg name="cycle_trigger" default="odometry"/>
  <!-- exit_at_end:=true ends omnidwa_sim (and so the launch) at the goal or the timeout -->
  <arg name="exit_at_end" default="false"/>
  <include file="$(find omnidwa_ros)/launch/planner.launch">
    <arg name="scenario" value="$(arg scenario)"/>
    <arg name="overrides" value="$(arg overrides)"/>
    <arg name="use_sim_time" value="true"/>
    <arg name="cycle_trigger" value="$(arg cycle_trigger)"/>
    <arg name="sync_threats" value="$(arg lockstep)"/>
  </include>
  <node pkg="omnidwa_ros" type="omnidwa_sim" name="omnidwa_sim" output="screen" required="true">
    <param name="scenario" value="$(arg scenario)"/>
    <rosparam param="overrides" subst_value="true">$(arg overrides)</rosparam>
    <param name="lockstep" value="$(arg lockstep)"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
    <param name="exit_at_end" value="$(arg exit_at_end)"/>
  </node>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find omnidwa_ros)/rviz/omnidwa.rviz"/>
</launch>
