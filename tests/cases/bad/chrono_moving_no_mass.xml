<?xml version="1.0" encoding="UTF-8" ?>
<case>
    <casedef>
        <constantsdef>
            <gravity x="0" y="0" z="-9.81" />
            <rhop0 value="1000" />
            <hswl value="0" auto="true" />
            <gamma value="7" />
            <speedsystem value="0" auto="true" />
            <coefsound value="20" />
            <speedsound value="0" auto="true" />
            <coefh value="1.0" />
            <cflnumber value="0.2" />
        </constantsdef>
        <mkconfig boundcount="240" fluidcount="9" />
        <geometry>
            <definition dp="0.05">
                <pointmin x="-0.2" y="0" z="-0.2" />
                <pointmax x="2.2" y="0" z="1.5" />
            </definition>
            <commands>
                <mainlist>
                    <setmkfluid mk="0" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="0" y="-1" z="0" />
                        <size x="0.5" y="2" z="0.5" />
                    </drawbox>
                    <setmkbound mk="0" />
                    <drawbox>
                        <boxfill>all ^ top</boxfill>
                        <point x="0" y="-1" z="0" />
                        <size x="2" y="2" z="1" />
                    </drawbox>
                    <setmkbound mk="5" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="1" y="-1" z="0.6" />
                        <size x="0.2" y="2" z="0.2" />
                    </drawbox>
                </mainlist>
            </commands>
        </geometry>
        <floatings>
            <floating mkbound="5" rhopbody="500" property="wood" />
        </floatings>
        <properties>
            <property name="wood" Kfric="0.5" Restitution_Coefficient="0.6" />
            <links>
                <link mkbound="0" property="wood" />
            </links>
        </properties>
        <motion>
        </motion>
    </casedef>
    <execution>
        <special>
            <chrono>
                <bodyfloating id="box" mkbound="5" />
                <bodymoving id="piston" mkbound="0" />
            </chrono>
        </special>
        <parameters>
            <parameter key="Visco" value="0.01" />
            <parameter key="TimeMax" value="1" />
            <parameter key="TimeOut" value="0.1" />
        </parameters>
    </execution>
</case>
