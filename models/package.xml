<?xml version="1.0"?>
<package format="2">
  <name>cobot_drake</name>
  <version>0.1.0</version>
  <description>The cobot-drake inspection cell: conveyor, containers, arm with gripper, products, human mannequin.</description>
  <maintainer email="cobot-drake@example.invalid">cobot-drake</maintainer>
  <license>BSD-3-Clause</license>
</package>
