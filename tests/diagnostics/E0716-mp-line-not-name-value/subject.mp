$LeftLegLength = 940
$RightLegLength 935
$LeftKneeWidth = 105
