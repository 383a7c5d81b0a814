<!DOCTYPE PickedPoints>
<PickedPoints>
 <DocumentData>
  <DataFileName name="" />
  <templateName name="" />
 </DocumentData>
 <point x="12.5" y="-3.25" z="100.0" active="1" name="CBP_R" />
 <point x="0.3333333333333333" y="0.6666666666666666" z="-0.1" active="1" name="CBD_R" />
</PickedPoints>
