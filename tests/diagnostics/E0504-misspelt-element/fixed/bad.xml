<!-- Form A on std/human: every element is a joint of the rule table. -->
<root>
  <left_crotch><left_knee><left_ankle/></left_knee></left_crotch>
  <right_crotch><right_knee><right_ankle/></right_knee></right_crotch>
</root>
