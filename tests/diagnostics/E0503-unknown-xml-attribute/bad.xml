<skeleton name="legs" up="y">
  <joint name="pelvis" avg="LASI RASI">
    <joint name="knee" marke="LKNE"/>
  </joint>
</skeleton>
