<?xml version="1.0" encoding="UTF-8" ?>
<!-- sphlink example: 3D dam break on an obstacle (the geometry of DualSPHysics' CaseDambreak:
     a 0.4 x 0.67 x 0.3 m water block in a 1.6 x 0.67 x 0.4 m open tank with a 0.12 m square building).
     dp = 0.0085 m gives 169,408 particles, the same as DualSPHysics/GenCase. -->
<case>
    <casedef>
        <constantsdef>
            <gravity x="0" y="0" z="-9.81" />
            <rhop0 value="1000" />
            <rhopgradient value="2" />
            <hswl value="0" auto="true" />
            <gamma value="7" />
            <speedsystem value="0" auto="true" />
            <coefsound value="20" />
            <speedsound value="0" auto="true" />
            <coefh value="1.0" comment="h = coefh*sqrt(3*dp^2)" />
            <cflnumber value="0.2" />
        </constantsdef>
        <mkconfig boundcount="240" fluidcount="9" />
        <geometry>
            <definition dp="0.0085">
                <pointmin x="-0.05" y="-0.05" z="-0.05" />
                <pointmax x="2" y="1" z="1" />
            </definition>
            <commands>
                <mainlist>
                    <setdrawmode mode="full" />
                    <setmkfluid mk="0" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="0" y="0" z="0" />
                        <size x="0.4" y="0.67" z="0.3" />
                    </drawbox>
                    <setmkbound mk="0" />
                    <drawbox>
                        <boxfill>all ^ top</boxfill>
                        <point x="0" y="0" z="0" />
                        <size x="1.6" y="0.67" z="0.4" />
                    </drawbox>
                    <shapeout file="Tank" reset="true" />
                    <setmkvoid />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="0.9" y="0.24" z="0" />
                        <size x="0.12" y="0.12" z="0.45" />
                    </drawbox>
                    <setmkbound mk="1" />
                    <drawbox>
                        <boxfill>top | left | right | front | back</boxfill>
                        <point x="0.9" y="0.24" z="0" />
                        <size x="0.12" y="0.12" z="0.45" />
                    </drawbox>
                    <setmkbound mk="10" />
                    <drawbox>
                        <boxfill>left</boxfill>
                        <point x="0.9" y="0.24" z="0" />
                        <size x="0.12" y="0.12" z="0.45" />
                    </drawbox>
                    <shapeout file="Building" />
                </mainlist>
            </commands>
        </geometry>
    </casedef>
    <execution>
        <parameters>
            <parameter key="StepAlgorithm" value="1" />
            <parameter key="VerletSteps" value="40" />
            <parameter key="Kernel" value="1" comment="1:Cubic spline" />
            <parameter key="ViscoTreatment" value="1" />
            <parameter key="Visco" value="0.1" />
            <parameter key="ViscoBoundFactor" value="1" />
            <parameter key="DensityDT" value="2" />
            <parameter key="DensityDTvalue" value="0.1" />
            <parameter key="TimeMax" value="1.6" />
            <parameter key="TimeOut" value="0.01" />
            <simulationdomain>
                <posmin x="default" y="default" z="default" />
                <posmax x="default" y="default" z="default + 50%" />
            </simulationdomain>
        </parameters>
    </execution>
</case>
