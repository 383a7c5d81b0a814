<!DOCTYPE PickedPoints>
<PickedPoints>
 <DocumentData>
  <DataFileName name="ulna_R.ply" />
  <templateName name="" />
  <DateTime time="10:21:07" date="2024-03-05" />
 </DocumentData>
 <point x="1e-07" y="-123456.78901234567" z="0.30000000000000004" active="1" name="with space" />
 <point x="-0.0" y="5e-300" z="1.7976931348623157e+308" active="1" name="comma, &quot;quoted&quot; &amp; &lt;xml&gt;" />
 <point x="1.0000000000000002" y="9.999999999999998" z="-7.0" active="1" name="Ulna_1" />
</PickedPoints>
