<?xml version="1.0"?>
<!-- Stub airframe for the harness.xmlfunc cross-check: it only hosts named functions that
     read the input properties test/x, test/y, test/z (declared below); nothing here flies. -->
<fdm_config name="xmlfunc_stub" version="2.0" release="ALPHA">
  <fileheader>
    <author>icerisk</author>
    <description>Function-evaluator test stub</description>
  </fileheader>
  <metrics>
    <wingarea unit="FT2">100</wingarea>
    <wingspan unit="FT">20</wingspan>
    <chord unit="FT">5</chord>
    <htailarea unit="FT2">0</htailarea>
    <htailarm unit="FT">0</htailarm>
    <vtailarea unit="FT2">0</vtailarea>
    <vtailarm unit="FT">0</vtailarm>
    <location name="AERORP" unit="IN"><x>0</x><y>0</y><z>0</z></location>
  </metrics>
  <mass_balance>
    <ixx unit="SLUG*FT2">1000</ixx>
    <iyy unit="SLUG*FT2">1000</iyy>
    <izz unit="SLUG*FT2">1000</izz>
    <emptywt unit="LBS">1000</emptywt>
    <location name="CG" unit="IN"><x>0</x><y>0</y><z>0</z></location>
  </mass_balance>
  <ground_reactions>
    <contact type="STRUCTURE" name="POINT">
      <location unit="IN"><x>0</x><y>0</y><z>-10</z></location>
      <static_friction>0.8</static_friction>
      <dynamic_friction>0.5</dynamic_friction>
      <spring_coeff unit="LBS/FT">10000</spring_coeff>
      <damping_coeff unit="LBS/FT/SEC">2000</damping_coeff>
    </contact>
  </ground_reactions>
  <flight_control name="inputs">
    <property value="0">test/x</property>
    <property value="0">test/y</property>
    <property value="0">test/z</property>
  </flight_control>
  <aerodynamics>
    <function name="test/table1">
      <table>
        <independentVar lookup="row">test/x</independentVar>
        <tableData>
          -2.0  1.0
           0.0  3.0
           1.5 -0.5
           4.0  2.0
        </tableData>
      </table>
    </function>
    <function name="test/table2">
      <table>
        <independentVar lookup="row">test/x</independentVar>
        <independentVar lookup="column">-test/y</independentVar>
        <tableData>
                 -1.0   0.0   2.0
          -2.0    1.0   2.0   4.0
           0.0    0.5  -1.0   3.0
           3.0    2.5   0.0  -2.0
        </tableData>
      </table>
    </function>
    <function name="test/table3">
      <t>
        <independentVar lookup="row">test/x</independentVar>
        <independentVar lookup="column">test/y</independentVar>
        <independentVar lookup="table">test/z</independentVar>
        <tableData breakPoint="-1.0">
                -1.0  1.0
          -2.0   1.0  2.0
           2.0   3.0  5.0
        </tableData>
        <tableData breakPoint="0.5">
                -1.0  1.0
          -2.0  -1.0  0.0
           2.0   4.0  1.0
        </tableData>
        <tableData breakPoint="2.0">
                -1.0  1.0
          -2.0   0.0  0.0
           2.0   6.0 -3.0
        </tableData>
      </t>
    </function>
    <function name="test/arith">
      <sum>
        <product><p>test/x</p><v>2.5</v><property>test/y</property></product>
        <difference><property>test/x</property><value>0.25</value><p>-test/z</p></difference>
        <quotient><p>test/y</p><sum><v>3.0</v><abs><p>test/z</p></abs></sum></quotient>
        <pow><sum><v>1.5</v><abs><p>test/x</p></abs></sum><v>1.3</v></pow>
        <sqrt><sum><v>0.1</v><abs><p>test/y</p></abs></sum></sqrt>
        <sin><p>test/x</p></sin>
        <cos><p>test/y</p></cos>
        <min><p>test/x</p><p>test/y</p><v>0.3</v></min>
        <max><p>test/x</p><p>test/y</p><v>-0.3</v></max>
        <product><v>0.1</v><p>test/table1</p><p>test/table2</p></product>
      </sum>
    </function>
    <function name="test/logic">
      <sum>
        <lt><p>test/x</p><p>test/y</p></lt>
        <product><v>2</v><le><p>test/x</p><v>0.5</v></le></product>
        <product><v>4</v><gt><p>test/y</p><v>0.5</v></gt></product>
        <product><v>8</v><ge><p>test/z</p><v>1.0</v></ge></product>
        <product><v>16</v><eq><p>test/x</p><v>0.0</v></eq></product>
        <product><v>32</v><nq><p>test/y</p><v>0.0</v></nq></product>
        <ifthen><gt><p>test/x</p><v>0</v></gt><p>test/table3</p><p>-test/arith</p></ifthen>
        <product><v>64</v><and><gt><p>test/x</p><v>0</v></gt><gt><p>test/y</p><v>0</v></gt></and></product>
        <product><v>128</v><or><lt><p>test/z</p><v>1</v></lt><lt><p>test/y</p><v>0</v></lt></or></product>
        <product><v>256</v><not><eq><p>test/x</p><v>0</v></eq></not></product>
      </sum>
    </function>
    <function name="test/trig">
      <sum>
        <tan><product><v>0.3</v><p>test/x</p></product></tan>
        <atan><p>test/y</p></atan>
        <toradians><p>test/z</p></toradians>
        <todegrees><product><v>0.01</v><p>test/x</p></product></todegrees>
      </sum>
    </function>
    <function name="test/ratio">
      <quotient><p>test/x</p><p>test/y</p></quotient>
    </function>
    <axis name="LIFT">
      <function name="test/lift-a"><product><v>2</v><p>test/x</p></product></function>
      <function name="test/lift-b"><p>test/table1</p></function>
    </axis>
  </aerodynamics>
</fdm_config>
