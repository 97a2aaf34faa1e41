<skeleton name="legs">
  <!-- saved as Latin-1: the é below is one byte -->
  <joint name="pelvis" marker="SACR"/>
</skeleton>
