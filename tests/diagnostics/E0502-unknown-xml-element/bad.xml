<skeleton name="legs" up="y">
  <joint name="pelvis" avg="LASI RASI">
    <jiont name="knee" marker="LKNE"/>
  </joint>
</skeleton>
