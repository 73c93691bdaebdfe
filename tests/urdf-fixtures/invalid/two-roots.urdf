<?xml version="1.0"?>
<!-- Not a serial chain: two roots (link b has no parent). -->
<robot name="two_roots">
  <link name="a"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  <link name="b"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  <link name="c"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  <joint name="j1" type="revolute"><parent link="a"/><child link="c"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>
