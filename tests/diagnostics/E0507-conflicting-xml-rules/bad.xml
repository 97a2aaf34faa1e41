<skeleton name="legs" up="y">
  <joint name="pelvis" marker="SACR" avg="LASI RASI">
    <joint name="knee" marker="LKNE"/>
  </joint>
</skeleton>
