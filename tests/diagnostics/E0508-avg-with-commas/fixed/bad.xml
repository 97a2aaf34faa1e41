<root avg="LASI RASI LPSI RPSI">
  <back1 avg="C7 CLAV"/>
</root>
