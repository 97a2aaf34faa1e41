<skeleton name="legs" up="y">
  <joint name="pelvis" avg="LASI RASI">
    <jiont name="left_knee" marker="LKNE"/>
  </joint>
</skeleton>
