<!DOCTYPE PickedPoints>
<PickedPoints>
 <point x="0.0" y="0.0" z="0.0" active="1" name="A" />
</PickedPoints>
