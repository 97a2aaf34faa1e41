<skeleton name="legs" up="y">
  <joint name="pelvis" avg="LASI RASI">
    <joint name="left_knee" marke="LKNE"/>
  </joint>
</skeleton>
