<skeleton name="legs" up="vertical">
  <joint name="pelvis" avg="LASI RASI"/>
</skeleton>
