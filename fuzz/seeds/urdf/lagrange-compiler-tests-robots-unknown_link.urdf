<robot name="unknown">
  <link name="a"/>
  <joint name="ab" type="revolute">
    <parent link="a"/>
    <child link="missing"/>
  </joint>
</robot>
