<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="FarFieldLink"
  guid="{6c1b9a52-3f0e-4d7a-9a41-2f5d8c0e7b13}"
  description="One direction of one LISA arm: truncated-Gaussian far field, power budget to the acquisition sensor, light-time delay"
  author="The lisa-acq developers"
  version="0.1.0"
  copyright="Copyright 2026 The lisa-acq developers"
  license="MIT"
  generationTool="lisa-acq"
  generationDateAndTime="2026-12-18T00:00:00Z"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">

  <CoSimulation
    modelIdentifier="FarFieldLink"
    needsExecutionTool="false"
    canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="true"
    maxOutputDerivativeOrder="1"
    canRunAsynchronuously="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="false"/>

  <UnitDefinitions>
    <Unit name="1"/>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/><DisplayUnit name="urad" factor="1e6"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="W"><BaseUnit kg="1" m="2" s="-3"/><DisplayUnit name="pW" factor="1e12"/></Unit>
  </UnitDefinitions>

  <LogCategories>
    <Category name="logStatusError" description="Errors: illegal calls, invalid arguments, model failures"/>
    <Category name="logStatusWarning" description="Warnings: a step beyond what the result holds for"/>
    <Category name="logCalls" description="Every FMI function call (debug)"/>
  </LogCategories>

  <DefaultExperiment startTime="0" stopTime="40" stepSize="0.1"/>

  <VendorAnnotations>
    <Tool name="lisa-acq">
      <Platform binaries="linux64" floor="manylinux2014" glibc="2.17" description="loads on x86-64 Linux with glibc 2.17 or newer: RHEL and CentOS 7 or later, Debian 8 or later, Ubuntu 14.04 or later, SLES 12 or later"/>
    </Tool>
  </VendorAnnotations>

  <ModelVariables>
    <!-- 1 -->
    <ScalarVariable name="wavelength" valueReference="0" causality="parameter" variability="fixed"
                    description="Laser wavelength lambda (paper: 1064 nm)">
      <Real unit="m" min="1e-07" max="0.0001" start="1.064e-06"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="aperture_radius" valueReference="1" causality="parameter" variability="fixed"
                    description="Transmit aperture radius R_A (paper: 40 cm telescope)">
      <Real unit="m" min="0.001" max="10" start="0.2"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="truncation_ratio" valueReference="2" causality="parameter" variability="fixed"
                    description="R_A/w0, aperture radius over Gaussian waist (paper: 1.12, maximises far-field peak power)">
      <Real unit="1" min="0.2" max="3" start="1.12"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="distance" valueReference="3" causality="parameter" variability="fixed"
                    description="Arm length L between the spacecraft (paper: 5 million km in every calculation)">
      <Real unit="m" min="1" max="100000000000.0" start="5000000000.0"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="rx_aperture_radius" valueReference="4" causality="parameter" variability="fixed"
                    description="Receive aperture radius (paper: same 40 cm telescope)">
      <Real unit="m" min="0.001" max="10" start="0.2"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="laser_power" valueReference="5" causality="parameter" variability="fixed"
                    description="Laser output power (paper: minimum 2 W)">
      <Real unit="W" min="0" max="1000" start="2.0"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="delivery_efficiency" valueReference="6" causality="parameter" variability="fixed"
                    description="Share of laser power delivered to the optical bench (paper: 80 %)">
      <Real unit="1" min="0" max="1" start="0.8"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="wavefront_efficiency" valueReference="7" causality="parameter" variability="fixed"
                    description="Transmission after wavefront error loss (paper: 10 % loss)">
      <Real unit="1" min="0" max="1" start="0.9"/>
    </ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="mode_efficiency" valueReference="8" causality="parameter" variability="fixed"
                    description="Remaining transmit and mode losses the paper does not itemise; default closes the chain to the paper's 540 pW at the receive telescope">
      <Real unit="1" min="0" max="1" start="0.8252"/>
    </ScalarVariable>
    <!-- 10 -->
    <ScalarVariable name="rx_transmission" valueReference="9" causality="parameter" variability="fixed"
                    description="Receive-path transmission from the telescope to the acquisition beam splitter; the paper gives none separately (1 = folded into sensor_share)">
      <Real unit="1" min="0" max="1" start="1.0"/>
    </ScalarVariable>
    <!-- 11 -->
    <ScalarVariable name="sensor_share" valueReference="10" causality="parameter" variability="fixed"
                    description="Share of the received power reaching the acquisition sensor; default is the paper's 22 pW / 540 pW (its stray-light path uses 1/40, see documentation)">
      <Real unit="1" min="0" max="1" start="0.04074"/>
    </ScalarVariable>
    <!-- 12 -->
    <ScalarVariable name="rx_dir_x" valueReference="11" causality="parameter" variability="fixed"
                    description="True direction of the receiver seen from the transmitter, x, relative to the transmitter's nominal pointing">
      <Real unit="rad" displayUnit="urad" min="-0.1" max="0.1" start="0.0"/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="rx_dir_y" valueReference="12" causality="parameter" variability="fixed"
                    description="True direction of the receiver seen from the transmitter, y, relative to the transmitter's nominal pointing">
      <Real unit="rad" displayUnit="urad" min="-0.1" max="0.1" start="0.0"/>
    </ScalarVariable>
    <!-- 14 -->
    <ScalarVariable name="tx_dir_x" valueReference="13" causality="parameter" variability="fixed"
                    description="True direction of the transmitter seen from the receiver, x, relative to the receiver's nominal pointing">
      <Real unit="rad" displayUnit="urad" min="-0.1" max="0.1" start="0.0"/>
    </ScalarVariable>
    <!-- 15 -->
    <ScalarVariable name="tx_dir_y" valueReference="14" causality="parameter" variability="fixed"
                    description="True direction of the transmitter seen from the receiver, y, relative to the receiver's nominal pointing">
      <Real unit="rad" displayUnit="urad" min="-0.1" max="0.1" start="0.0"/>
    </ScalarVariable>
    <!-- 16 -->
    <ScalarVariable name="tx_point_x" valueReference="15" causality="input" variability="continuous"
                    description="Transmitter's inertial line of sight, x">
      <Real unit="rad" displayUnit="urad" start="0.0"/>
    </ScalarVariable>
    <!-- 17 -->
    <ScalarVariable name="tx_point_y" valueReference="16" causality="input" variability="continuous"
                    description="Transmitter's inertial line of sight, y">
      <Real unit="rad" displayUnit="urad" start="0.0"/>
    </ScalarVariable>
    <!-- 18 -->
    <ScalarVariable name="rx_point_x" valueReference="17" causality="input" variability="continuous"
                    description="Receiver's inertial line of sight, x">
      <Real unit="rad" displayUnit="urad" start="0.0"/>
    </ScalarVariable>
    <!-- 19 -->
    <ScalarVariable name="rx_point_y" valueReference="18" causality="input" variability="continuous"
                    description="Receiver's inertial line of sight, y">
      <Real unit="rad" displayUnit="urad" start="0.0"/>
    </ScalarVariable>
    <!-- 20 -->
    <ScalarVariable name="sensor_power" valueReference="19" causality="output" variability="continuous"
                    description="Power on the receiver's acquisition sensor, delayed by the one-way light time">
      <Real unit="W" displayUnit="pW"/>
    </ScalarVariable>
    <!-- 21 -->
    <ScalarVariable name="spot_x" valueReference="20" causality="output" variability="continuous"
                    description="Where the transmitter appears relative to the receiver's line of sight, x (at reception)">
      <Real unit="rad" displayUnit="urad"/>
    </ScalarVariable>
    <!-- 22 -->
    <ScalarVariable name="spot_y" valueReference="21" causality="output" variability="continuous"
                    description="Where the transmitter appears relative to the receiver's line of sight, y (at reception)">
      <Real unit="rad" displayUnit="urad"/>
    </ScalarVariable>
    <!-- 23 -->
    <ScalarVariable name="offset" valueReference="22" causality="output" variability="continuous"
                    description="Angular distance between beam centre and receiver at emission">
      <Real unit="rad" displayUnit="urad"/>
    </ScalarVariable>
    <!-- 24 -->
    <ScalarVariable name="beam_radius" valueReference="23" causality="calculatedParameter" variability="fixed"
                    description="1/e^2 half-angle of the far-field intensity">
      <Real unit="rad" displayUnit="urad"/>
    </ScalarVariable>
    <!-- 25 -->
    <ScalarVariable name="clipped_fraction" valueReference="24" causality="calculatedParameter" variability="fixed"
                    description="Share of the Gaussian's power clipped by the aperture, exp(-2 (R_A/w0)^2)">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 26 -->
    <ScalarVariable name="link_loss" valueReference="25" causality="calculatedParameter" variability="fixed"
                    description="On-axis power into the receive aperture per transmitted power">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 27 -->
    <ScalarVariable name="light_time" valueReference="26" causality="calculatedParameter" variability="fixed"
                    description="One-way light time L/c">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- 28 -->
    <ScalarVariable name="telescope_peak_power" valueReference="27" causality="calculatedParameter" variability="fixed"
                    description="On-axis power collected by the receive telescope">
      <Real unit="W" displayUnit="pW"/>
    </ScalarVariable>
    <!-- 29 -->
    <ScalarVariable name="sensor_peak_power" valueReference="28" causality="calculatedParameter" variability="fixed"
                    description="On-axis power on the acquisition sensor (P_max of the paper's Eq. Signal)">
      <Real unit="W" displayUnit="pW"/>
    </ScalarVariable>
    <!-- 30 -->
    <ScalarVariable name="propagation_delay" valueReference="29" causality="parameter" variability="fixed"
                    description="Delay the far field by the light time (false: it reaches the receiver at emission, for open-loop studies such as single-scan campaigns, where only the pattern matters)">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- 31 -->
    <ScalarVariable name="rx_point_time" valueReference="30" causality="input" variability="continuous"
                    description="The time rx_point refers to (the receiving mirror's point_time); -1: unknown">
      <Real unit="s" min="-1" max="1e9" start="-1"/>
    </ScalarVariable>
    <!-- 32 -->
    <ScalarVariable name="spot_time" valueReference="31" causality="output" variability="continuous"
                    description="The time spot_x/spot_y refer to: rx_point_time passed on">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- 33 -->
    <ScalarVariable name="tx_point_time" valueReference="32" causality="input" variability="continuous"
                    description="The time tx_point refers to (the transmitting mirror's point_time): the emitted direction is recorded from then on; -1: unknown, from the step's start">
      <Real unit="s" min="-1" max="1e9" start="-1"/>
    </ScalarVariable>
  </ModelVariables>

  <ModelStructure>
    <Outputs>
      <Unknown index="20" dependencies="16 17"/>
      <Unknown index="21" dependencies="18"/>
      <Unknown index="22" dependencies="19"/>
      <Unknown index="23" dependencies="16 17"/>
      <Unknown index="32" dependencies="31"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="20"/>
      <Unknown index="21"/>
      <Unknown index="22"/>
      <Unknown index="23"/>
      <Unknown index="24"/>
      <Unknown index="25"/>
      <Unknown index="26"/>
      <Unknown index="27"/>
      <Unknown index="28"/>
      <Unknown index="29"/>
      <Unknown index="32"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
