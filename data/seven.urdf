<robot name="seven">
<link name="base"/>
<link name="link1"><inertial><origin xyz="0.0039 0.0021 -0.0476" rpy="0 0 0"/><mass value="4.97"/><inertia ixx="0.7034" ixy="0" ixz="0" iyy="0.7066" iyz="0" izz="0.0091"/></inertial></link>
<joint name="j1" type="revolute"><parent link="base"/><child link="link1"/><origin xyz="0.0 0.0 0.333" rpy="0.0 0 0"/><axis xyz="0 0 1"/></joint>
<link name="link2"><inertial><origin xyz="-0.0031 -0.0287 0.0034" rpy="0 0 0"/><mass value="0.646"/><inertia ixx="0.008" ixy="0" ixz="0" iyy="0.0281" iyz="0" izz="0.026"/></inertial></link>
<joint name="j2" type="revolute"><parent link="link1"/><child link="link2"/><origin xyz="0.0 0.0 0.0" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/></joint>
<link name="link3"><inertial><origin xyz="0.0275 0.0392 -0.0666" rpy="0 0 0"/><mass value="3.228"/><inertia ixx="0.0372" ixy="0" ixz="0" iyy="0.0361" iyz="0" izz="0.0108"/></inertial></link>
<joint name="j3" type="revolute"><parent link="link2"/><child link="link3"/><origin xyz="0.0 -0.316 0.0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/></joint>
<link name="link4"><inertial><origin xyz="-0.0532 0.1044 0.0274" rpy="0 0 0"/><mass value="3.587"/><inertia ixx="0.0259" ixy="0" ixz="0" iyy="0.0196" iyz="0" izz="0.0283"/></inertial></link>
<joint name="j4" type="revolute"><parent link="link3"/><child link="link4"/><origin xyz="0.0825 0.0 0.0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/></joint>
<link name="link5"><inertial><origin xyz="-0.0118 0.0426 -0.1054" rpy="0 0 0"/><mass value="1.226"/><inertia ixx="0.0355" ixy="0" ixz="0" iyy="0.0294" iyz="0" izz="0.0086"/></inertial></link>
<joint name="j5" type="revolute"><parent link="link4"/><child link="link5"/><origin xyz="-0.0825 0.384 0.0" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/></joint>
<link name="link6"><inertial><origin xyz="0.0601 -0.0141 0.0104" rpy="0 0 0"/><mass value="1.666"/><inertia ixx="0.002" ixy="0" ixz="0" iyy="0.0043" iyz="0" izz="0.0054"/></inertial></link>
<joint name="j6" type="revolute"><parent link="link5"/><child link="link6"/><origin xyz="0.0 0.0 0.0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/></joint>
<link name="link7"><inertial><origin xyz="0.0105 -0.0043 0.0616" rpy="0 0 0"/><mass value="0.735"/><inertia ixx="0.0126" ixy="0" ixz="0" iyy="0.0101" iyz="0" izz="0.0048"/></inertial></link>
<joint name="j7" type="revolute"><parent link="link6"/><child link="link7"/><origin xyz="0.088 0.0 0.0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/></joint>
</robot>