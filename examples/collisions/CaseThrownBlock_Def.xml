<?xml version="1.0" encoding="UTF-8" ?>
<!-- sphlink example: the seed's collision test (its Figures 31-33). A soft-wood block (0.5 m, 150 kg) thrown at
     (6, 0, 6) m/s with 8 rad/s of spin lands on a steel floor and bounces (no fluid). contactmethod 0 = NSC,
     1 = SMC; `sphlink run CaseThrownBlock_Def.xml` writes ChronoBody_forces.csv and the block's motion.
     thrown_block_ensemble.py next to it compares the two contact methods over many throws. -->
<case>
    <casedef>
        <constantsdef>
            <gravity x="0" y="0" z="-9.81" units_comment="m/s^2" />
            <rhop0 value="1000" units_comment="kg/m^3" />
            <hswl value="0" auto="true" />
            <gamma value="7" />
            <speedsystem value="3" auto="false" comment="no fluid: the speed of sound only sets dt" />
            <coefsound value="20" />
            <speedsound value="0" auto="true" />
            <coefh value="1" />
            <cflnumber value="0.2" />
        </constantsdef>
        <mkconfig boundcount="240" fluidcount="9" />
        <geometry>
            <definition dp="0.05" units_comment="metres (m)">
                <pointmin x="-1.0" y="-0.5" z="-0.5" />
                <pointmax x="10.0" y="1.5" z="6.0" />
            </definition>
            <commands>
                <mainlist>
                    <setshapemode>real | bound</setshapemode>
                    <setdrawmode mode="full" />
                    <setmkbound mk="10" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="-0.5" y="-0.5" z="-0.1" />
                        <size x="10.0" y="1.5" z="0.1" />
                    </drawbox>
                    <setmkbound mk="50" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="0.0" y="0.0" z="0.8" />
                        <size x="0.5" y="0.5" z="0.5" />
                    </drawbox>
                </mainlist>
            </commands>
        </geometry>
        <floatings>
            <floating mkbound="50" relativeweight="1.2" property="soft-wood">
                <linearvelini x="6" y="0" z="6" units_comment="m/s" />
                <angularvelini x="0" y="8" z="0" units_comment="rad/s" />
            </floating>
        </floatings>
        <properties>
            <property name="soft-wood">
                <Young_Modulus value="70000000.0" comment="Young Modulus (N/m2)" />
                <PoissonRatio value="0.10" comment="Poisson Ratio (-)" />
                <Restitution_Coefficient value="0.50" comment="Restitution Coefficient (-)" />
                <Kfric value="0.75" comment="Kinetic friction coefficient" />
            </property>
            <property name="steel">
                <Young_Modulus value="210000000000.0" comment="Young Modulus (N/m2)" />
                <PoissonRatio value="0.30" comment="Poisson Ratio (-)" />
                <Restitution_Coefficient value="0.80" comment="Restitution Coefficient (-)" />
                <Kfric value="0.45" comment="Kinetic friction coefficient" />
            </property>
            <links>
                <link mkbound="10" property="steel" comment="the floor" />
            </links>
        </properties>
    </casedef>
    <execution>
        <special>
            <chrono>
                <savedata value="0.01" comment="ChronoBody_forces.csv every 0.01 s" />
                <collision activate="true">
                    <distancedp value="0.5" comment="collision surfaces dp/2 out of the particle layers" />
                    <contactmethod value="0" comment="0: NSC (Non Smooth Contacts), 1: SMC (SMooth Contacts)" />
                </collision>
                <bodyfixed id="Domain" mkbound="10" modelfile="AutoActual" />
                <bodyfloating id="Box" mkbound="50" modelfile="AutoActual" />
            </chrono>
        </special>
        <parameters>
            <parameter key="StepAlgorithm" value="2" comment="Symplectic" />
            <parameter key="Kernel" value="2" comment="Wendland" />
            <parameter key="ViscoTreatment" value="1" />
            <parameter key="Visco" value="0.01" />
            <parameter key="RigidAlgorithm" value="3" comment="Chrono" />
            <parameter key="TimeMax" value="3.0" units_comment="seconds" />
            <parameter key="TimeOut" value="0.01" units_comment="seconds" />
        </parameters>
    </execution>
</case>
