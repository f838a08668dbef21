<robot name="fixed">
  <link name="a"/>
  <link name="b"/>
  <joint name="ab" type="fixed">
    <parent link="a"/>
    <child link="b"/>
  </joint>
</robot>
