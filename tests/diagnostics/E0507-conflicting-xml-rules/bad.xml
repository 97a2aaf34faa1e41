<skeleton name="legs" up="y">
  <joint name="pelvis" marker="SACR" avg="LASI RASI">
    <joint name="left_knee" marker="LKNE"/>
  </joint>
</skeleton>
