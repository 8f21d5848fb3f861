<?xml version="1.0" encoding="UTF-8" ?>
<!-- A 0.2 m block (mkbound 1, 8 kg) hanging in air from a fixed plate (mkbound 0) on a linear spring
     (k = 800 N/m, c = 4 N s/m, L0 = 0.5 m), heave only; no fluid: sphlink runs the multibody engine alone.
     Used by tests/test_chrono_run.py for the ChronoExchange/ChronoBody/ChronoLink CSV outputs. -->
<case>
    <casedef>
        <constantsdef>
            <gravity x="0" y="0" z="-9.81" />
            <rhop0 value="1000" />
            <hswl value="0" auto="true" />
            <gamma value="7" />
            <speedsystem value="2" auto="false" />
            <coefsound value="20" />
            <speedsound value="0" auto="true" />
            <coefh value="1.0" />
            <cflnumber value="0.2" />
        </constantsdef>
        <mkconfig boundcount="240" fluidcount="9" />
        <geometry>
            <definition dp="0.05">
                <pointmin x="-1" y="-1" z="-1" />
                <pointmax x="1" y="1" z="2" />
            </definition>
            <commands>
                <mainlist>
                    <setmkbound mk="0" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="-0.2" y="-0.2" z="1.5" />
                        <size x="0.4" y="0.4" z="0.1" />
                    </drawbox>
                    <setmkbound mk="1" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="-0.1" y="-0.1" z="0.8" />
                        <size x="0.2" y="0.2" z="0.2" />
                    </drawbox>
                </mainlist>
            </commands>
        </geometry>
        <floatings>
            <floating mkbound="1">
                <massbody value="8" />
                <translationDOF x="0" y="0" z="1" />
                <rotationDOF x="0" y="0" z="0" />
            </floating>
        </floatings>
    </casedef>
    <execution>
        <special>
            <chrono>
                <savedata value="0.01" />
                <bodyfixed id="plate" mkbound="0" />
                <bodyfloating id="block" mkbound="1" />
                <link_linearspring idbody1="block" idbody2="plate">
                    <point_fb1 x="0" y="0" z="1.0" />
                    <point_fb2 x="0" y="0" z="1.5" />
                    <stiffness value="800" />
                    <damping value="4" />
                    <rest_length value="0.5" />
                    <savevtk>
                        <nside value="16" />
                    </savevtk>
                </link_linearspring>
            </chrono>
        </special>
        <parameters>
            <parameter key="StepAlgorithm" value="2" />
            <parameter key="Visco" value="0.01" />
            <parameter key="DtFixed" value="1e-3" />
            <parameter key="TimeMax" value="1" />
            <parameter key="TimeOut" value="0.1" />
        </parameters>
    </execution>
</case>
