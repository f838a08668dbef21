<?xml version="1.0"?>
<!-- A serial chain of 12 revolute links, as scripts/long-chains.sh writes them, for tests/ui/robot/too-many-joints.rs. -->
<robot name="chain12"><link name="l0"/>
<link name="l1"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.0005"/></inertial></link>
<joint name="j1" type="revolute"><parent link="l0"/><child link="l1"/><origin xyz="0 0 0.1"/><axis xyz="0 1 0"/></joint>
<link name="l2"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.0005"/></inertial></link>
<joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/></joint>
<link name="l3"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.0005"/></inertial></link>
<joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/><origin xyz="0 0 0.1"/><axis xyz="1 0 0"/></joint>
<link name="l4"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.0005"/></inertial></link>
<joint name="j4" type="revolute"><parent link="l3"/><child link="l4"/><origin xyz="0 0 0.1"/><axis xyz="0 1 0"/></joint>
<link name="l5"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.0005"/></inertial></link>
<joint name="j5" type="revolute"><parent link="l4"/><child link="l5"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/></joint>
<link name="l6"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.0005"/></inertial></link>
<joint name="j6" type="revolute"><parent link="l5"/><child link="l6"/><origin xyz="0 0 0.1"/><axis xyz="1 0 0"/></joint>
<link name="l7"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.0005"/></inertial></link>
<joint name="j7" type="revolute"><parent link="l6"/><child link="l7"/><origin xyz="0 0 0.1"/><axis xyz="0 1 0"/></joint>
<link name="l8"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.0005"/></inertial></link>
<joint name="j8" type="revolute"><parent link="l7"/><child link="l8"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/></joint>
<link name="l9"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.0005"/></inertial></link>
<joint name="j9" type="revolute"><parent link="l8"/><child link="l9"/><origin xyz="0 0 0.1"/><axis xyz="1 0 0"/></joint>
<link name="l10"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.0005"/></inertial></link>
<joint name="j10" type="revolute"><parent link="l9"/><child link="l10"/><origin xyz="0 0 0.1"/><axis xyz="0 1 0"/></joint>
<link name="l11"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.0005"/></inertial></link>
<joint name="j11" type="revolute"><parent link="l10"/><child link="l11"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/></joint>
<link name="l12"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.0005"/></inertial></link>
<joint name="j12" type="revolute"><parent link="l11"/><child link="l12"/><origin xyz="0 0 0.1"/><axis xyz="1 0 0"/></joint>
</robot>
