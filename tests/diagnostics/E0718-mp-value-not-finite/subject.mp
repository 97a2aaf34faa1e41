$Bodymass = 65
$LeftLegLength = 1e400
