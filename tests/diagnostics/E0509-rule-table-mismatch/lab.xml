<!-- Form A, written for the rule table lab_rules.skel, checked without it. -->
<root>
  <pelvis>
    <femur_l><tibia_l/></femur_l>
    <femur_r><tibia_r/></femur_r>
  </pelvis>
</root>
