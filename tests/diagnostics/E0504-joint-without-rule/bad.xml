<!-- Form A: the paper's joint names take their rules from std/human. -->
<root>
  <left_crotch><left_knee><left_ankle><left_toe/></left_ankle></left_knee></left_crotch>
  <right_crotch><right_knee><right_ankle><right_toe/></right_ankle></right_knee></right_crotch>
  <tail/>
</root>
