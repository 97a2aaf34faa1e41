<skeleton name="legs" up="y">
  <joint name="pelvis" avg="LASI RASI">
    <joint marker="LKNE"/>
  </joint>
</skeleton>
