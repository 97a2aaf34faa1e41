<skeleton name="legs" up="y">
  <joint name="pelvis" avg="LASI RASI">
    <joint name="knee" marker="LKNE"/>
    <joint name="knee" marker="RKNE"/>
  </joint>
</skeleton>
