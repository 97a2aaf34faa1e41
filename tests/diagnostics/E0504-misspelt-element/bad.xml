<!-- Form A on std/human: `left_ankel` is no joint of the rule table. -->
<root>
  <left_crotch><left_knee><left_ankel/></left_knee></left_crotch>
  <right_crotch><right_knee><right_ankle/></right_knee></right_crotch>
</root>
