<robot name="unsupported">
  <link name="world"/>
  <link name="base"/>
  <joint name="slide" type="planar">
    <parent link="world"/>
    <child link="base"/>
  </joint>
  <link name="finger"/>
  <joint name="follow" type="revolute">
    <parent link="base"/>
    <child link="finger"/>
    <mimic joint="other" multiplier="1"/>
  </joint>
  <sensor name="camera"/>
</robot>
