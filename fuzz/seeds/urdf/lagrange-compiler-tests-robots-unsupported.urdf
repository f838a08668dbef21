<robot name="unsupported">
  <link name="world"/>
  <link name="base"/>
  <joint name="float" type="floating">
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
