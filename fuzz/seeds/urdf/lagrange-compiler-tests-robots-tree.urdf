<robot name="tree">
  <link name="a"/>
  <link name="b"/>
  <link name="c"/>
  <joint name="ab" type="revolute">
    <parent link="a"/>
    <child link="b"/>
  </joint>
  <joint name="cb" type="revolute">
    <parent link="c"/>
    <child link="b"/>
  </joint>
</robot>
