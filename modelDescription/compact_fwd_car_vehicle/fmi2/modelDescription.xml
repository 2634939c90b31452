<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="compact_fwd_car" guid="{aab10959-e358-49e2-71a2-8b0e0cfb95cd}" description="Longitudinal vehicle on slip tyres: Magic Formula with slip relaxation, load transfer, drag, rolling resistance and grade" generationTool="Driveline fmu-build 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="Vehicle" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="rpm" factor="9.549296585513721"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
      <DisplayUnit name="km/h" factor="3.6"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="s/m">
      <BaseUnit m="-1" s="1"/>
    </Unit>
    <Unit name="kg/m3">
      <BaseUnit kg="1" m="-3"/>
    </Unit>
    <Unit name="m2">
      <BaseUnit m="2"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logAll" description="Debug messages"/>
    <Category name="logStatusWarning" description="Warnings"/>
    <Category name="logStatusDiscard" description="Steps that could not be completed"/>
    <Category name="logStatusError" description="Errors: bad input, wrong call sequence, invalid parameters"/>
    <Category name="logStatusFatal" description="Internal errors"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="front_left.speed" valueReference="1" description="Speed of the driven wheel front_left (the driveline&apos;s)" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="rpm" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="front_right.speed" valueReference="2" description="Speed of the driven wheel front_right (the driveline&apos;s)" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="rpm" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="grade" valueReference="3" description="Road grade, positive uphill" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="front_left.torque" valueReference="4" description="Torque of the tyre on wheel front_left, -Fx R (the driveline port&apos;s load)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="front_left.fx" valueReference="5" description="Longitudinal force of the road on tyre front_left, forward positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="front_left.fz" valueReference="6" description="Normal load of tyre front_left" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="front_left.slip" valueReference="7" description="Longitudinal slip of tyre front_left (the relaxed slip)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="front_right.torque" valueReference="8" description="Torque of the tyre on wheel front_right, -Fx R (the driveline port&apos;s load)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="front_right.fx" valueReference="9" description="Longitudinal force of the road on tyre front_right, forward positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="front_right.fz" valueReference="10" description="Normal load of tyre front_right" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="front_right.slip" valueReference="11" description="Longitudinal slip of tyre front_right (the relaxed slip)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="rear_left.torque" valueReference="12" description="Torque of the tyre on wheel rear_left, -Fx R (the driveline port&apos;s load)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="rear_left.fx" valueReference="13" description="Longitudinal force of the road on tyre rear_left, forward positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="rear_left.fz" valueReference="14" description="Normal load of tyre rear_left" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="rear_left.slip" valueReference="15" description="Longitudinal slip of tyre rear_left (the relaxed slip)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="rear_left.speed" valueReference="16" description="Speed of the undriven wheel rear_left" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="rpm"/>
    </ScalarVariable>
    <ScalarVariable name="rear_right.torque" valueReference="17" description="Torque of the tyre on wheel rear_right, -Fx R (the driveline port&apos;s load)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="rear_right.fx" valueReference="18" description="Longitudinal force of the road on tyre rear_right, forward positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="rear_right.fz" valueReference="19" description="Normal load of tyre rear_right" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="rear_right.slip" valueReference="20" description="Longitudinal slip of tyre rear_right (the relaxed slip)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="rear_right.speed" valueReference="21" description="Speed of the undriven wheel rear_right" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="rpm"/>
    </ScalarVariable>
    <ScalarVariable name="vehicle.velocity" valueReference="22" description="Velocity of the vehicle" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s" displayUnit="km/h"/>
    </ScalarVariable>
    <ScalarVariable name="vehicle.position" valueReference="23" description="Distance travelled since the start" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="vehicle.acceleration" valueReference="24" description="Acceleration of the vehicle" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="initial_velocity" valueReference="25" description="Velocity at the start, every wheel rolling without slip (give the driveline&apos;s initial wheel speed times the tyre radius)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" displayUnit="km/h" start="3.79"/>
    </ScalarVariable>
    <ScalarVariable name="air_density" valueReference="26" description="Field &apos;air_density&apos; of the vehicle file" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg/m3" start="1.2"/>
    </ScalarVariable>
    <ScalarVariable name="cg_height" valueReference="27" description="Field &apos;cg_height&apos; of the vehicle file" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.55"/>
    </ScalarVariable>
    <ScalarVariable name="cg_to_front" valueReference="28" description="Field &apos;cg_to_front&apos; of the vehicle file" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.98"/>
    </ScalarVariable>
    <ScalarVariable name="drag_area" valueReference="29" description="Field &apos;drag_area&apos; of the vehicle file" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m2" start="0.64"/>
    </ScalarVariable>
    <ScalarVariable name="front.tyre.curvature" valueReference="30" description="Field &apos;front.tyre.curvature&apos; of the vehicle file" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.3"/>
    </ScalarVariable>
    <ScalarVariable name="front.tyre.friction" valueReference="31" description="Field &apos;front.tyre.friction&apos; of the vehicle file" causality="parameter" variability="fixed" initial="exact">
      <Real start="1.1"/>
    </ScalarVariable>
    <ScalarVariable name="front.tyre.radius" valueReference="32" description="Field &apos;front.tyre.radius&apos; of the vehicle file" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.287"/>
    </ScalarVariable>
    <ScalarVariable name="front.tyre.relaxation_length" valueReference="33" description="Field &apos;front.tyre.relaxation_length&apos; of the vehicle file" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="front.tyre.rolling_resistance" valueReference="34" description="Field &apos;front.tyre.rolling_resistance&apos; of the vehicle file" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.012"/>
    </ScalarVariable>
    <ScalarVariable name="front.tyre.shape" valueReference="35" description="Field &apos;front.tyre.shape&apos; of the vehicle file" causality="parameter" variability="fixed" initial="exact">
      <Real start="1.65"/>
    </ScalarVariable>
    <ScalarVariable name="front.tyre.slip_stiffness" valueReference="36" description="Field &apos;front.tyre.slip_stiffness&apos; of the vehicle file" causality="parameter" variability="fixed" initial="exact">
      <Real start="20"/>
    </ScalarVariable>
    <ScalarVariable name="gravity" valueReference="37" description="Field &apos;gravity&apos; of the vehicle file" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" start="9.81"/>
    </ScalarVariable>
    <ScalarVariable name="low_speed" valueReference="38" description="Field &apos;low_speed&apos; of the vehicle file" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" displayUnit="km/h" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="low_speed_damping" valueReference="39" description="Field &apos;low_speed_damping&apos; of the vehicle file" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s/m" start="0.02"/>
    </ScalarVariable>
    <ScalarVariable name="mass" valueReference="40" description="Field &apos;mass&apos; of the vehicle file" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" start="1270"/>
    </ScalarVariable>
    <ScalarVariable name="rear.tyre.curvature" valueReference="41" description="Field &apos;rear.tyre.curvature&apos; of the vehicle file" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.3"/>
    </ScalarVariable>
    <ScalarVariable name="rear.tyre.friction" valueReference="42" description="Field &apos;rear.tyre.friction&apos; of the vehicle file" causality="parameter" variability="fixed" initial="exact">
      <Real start="1.1"/>
    </ScalarVariable>
    <ScalarVariable name="rear.tyre.radius" valueReference="43" description="Field &apos;rear.tyre.radius&apos; of the vehicle file" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.287"/>
    </ScalarVariable>
    <ScalarVariable name="rear.tyre.relaxation_length" valueReference="44" description="Field &apos;rear.tyre.relaxation_length&apos; of the vehicle file" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="rear.tyre.rolling_resistance" valueReference="45" description="Field &apos;rear.tyre.rolling_resistance&apos; of the vehicle file" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.012"/>
    </ScalarVariable>
    <ScalarVariable name="rear.tyre.shape" valueReference="46" description="Field &apos;rear.tyre.shape&apos; of the vehicle file" causality="parameter" variability="fixed" initial="exact">
      <Real start="1.65"/>
    </ScalarVariable>
    <ScalarVariable name="rear.tyre.slip_stiffness" valueReference="47" description="Field &apos;rear.tyre.slip_stiffness&apos; of the vehicle file" causality="parameter" variability="fixed" initial="exact">
      <Real start="20"/>
    </ScalarVariable>
    <ScalarVariable name="rear.wheel_inertia" valueReference="48" description="Field &apos;rear.wheel_inertia&apos; of the vehicle file" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" start="0.9"/>
    </ScalarVariable>
    <ScalarVariable name="wheelbase" valueReference="49" description="Field &apos;wheelbase&apos; of the vehicle file" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="2.58"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="5" dependencies="2 3 4"/>
      <Unknown index="6" dependencies="2 3 4"/>
      <Unknown index="7" dependencies="2 3 4"/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies="2 3 4"/>
      <Unknown index="10" dependencies="2 3 4"/>
      <Unknown index="11" dependencies="2 3 4"/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies="2 3 4"/>
      <Unknown index="14" dependencies="2 3 4"/>
      <Unknown index="15" dependencies="2 3 4"/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies="2 3 4"/>
      <Unknown index="19" dependencies="2 3 4"/>
      <Unknown index="20" dependencies="2 3 4"/>
      <Unknown index="21" dependencies=""/>
      <Unknown index="22" dependencies=""/>
      <Unknown index="23" dependencies=""/>
      <Unknown index="24" dependencies=""/>
      <Unknown index="25" dependencies="2 3 4"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
      <Unknown index="21"/>
      <Unknown index="22"/>
      <Unknown index="23"/>
      <Unknown index="24"/>
      <Unknown index="25"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
