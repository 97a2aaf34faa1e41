<root>
  <back1><back2><throat>
    <head/>
  </back2></back1>
</root>
