<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="IfpMirror"
  guid="{c5b27e90-1d4a-4f63-a8e5-3b9d60f2c471}"
  description="In-field pointing mirror of one transceiver: Archimedean search spiral at constant speed, re-pointing to the measured direction"
  author="The lisa-acq developers"
  version="0.1.0"
  copyright="Copyright 2026 The lisa-acq developers"
  license="MIT"
  generationTool="lisa-acq"
  generationDateAndTime="2026-12-18T00:00:00Z"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">

  <CoSimulation
    modelIdentifier="IfpMirror"
    needsExecutionTool="false"
    canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="false"
    maxOutputDerivativeOrder="1"
    canRunAsynchronuously="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="false"/>

  <UnitDefinitions>
    <Unit name="1"/>
    <Unit name="Hz"><BaseUnit s="-1"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/><DisplayUnit name="urad" factor="1e6"/></Unit>
    <Unit name="rad/s"><BaseUnit rad="1" s="-1"/><DisplayUnit name="urad/s" factor="1e6"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>

  <LogCategories>
    <Category name="logStatusError" description="Errors: illegal calls, invalid arguments, model failures"/>
    <Category name="logStatusWarning" description="Warnings: a step beyond what the result holds for"/>
    <Category name="logCalls" description="Every FMI function call (debug)"/>
  </LogCategories>

  <DefaultExperiment startTime="0" stopTime="300" stepSize="0.005"/>

  <VendorAnnotations>
    <Tool name="lisa-acq">
      <Platform binaries="linux64" floor="manylinux2014" glibc="2.17" description="loads on x86-64 Linux with glibc 2.17 or newer: RHEL and CentOS 7 or later, Debian 8 or later, Ubuntu 14.04 or later, SLES 12 or later"/>
    </Tool>
  </VendorAnnotations>

  <ModelVariables>
    <!-- 1 -->
    <ScalarVariable name="role" valueReference="0" causality="parameter" variability="fixed"
                    description="0 = scanner (traces the search spiral), 1 = waiter (holds its nominal pointing until it detects the other beam)">
      <Integer min="0" max="1" start="0"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="scan_speed" valueReference="1" causality="parameter" variability="fixed"
                    description="Scan speed gamma along the spiral (paper's LISA configuration: 200 urad/s)">
      <Real unit="rad/s" displayUnit="urad/s" min="1e-08" max="0.1" start="0.0002"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="track_width" valueReference="2" causality="parameter" variability="fixed"
                    description="Track width D_t of the Archimedean spiral; default gives an analytical P_fail of 4.55 % at 200 urad/s for sigma_n 0.7 urad (lisa-acq rd --at 200)">
      <Real unit="rad" displayUnit="urad" min="1e-09" max="0.001" start="3.854e-06"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="sigma_uc" valueReference="3" causality="parameter" variability="fixed"
                    description="1-sigma pointing uncertainty per axis sigma_uc (paper: 14.5 urad)">
      <Real unit="rad" displayUnit="urad" min="1e-08" max="0.01" start="1.45e-05"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="scan_confidence" valueReference="4" causality="parameter" variability="fixed"
                    description="F: the scan covers R_uc = F sigma_uc (paper: 3.44 for 3 sigma Rayleigh, 4.40 for 4 sigma)">
      <Real unit="1" min="0.1" max="10" start="3.44"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="scan_radius" valueReference="5" causality="parameter" variability="fixed"
                    description="Scan radius R_uc; 0 means scan_confidence * sigma_uc">
      <Real unit="rad" displayUnit="urad" min="0" max="0.1" start="0.0"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="max_scans" valueReference="6" causality="parameter" variability="fixed"
                    description="Scans started at most before the mirror gives up">
      <Integer min="1" max="1000" start="5"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="reorient_time" valueReference="7" causality="parameter" variability="fixed"
                    description="T_rd: time from detection until the line of sight is on the measured direction (paper: 1 s)">
      <Real unit="s" min="0" max="10000" start="1.0"/>
    </ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="mirror_jitter_rms" valueReference="8" causality="parameter" variability="fixed"
                    description="RMS of the mirror's own pointing jitter per axis, white and held at mirror_jitter_rate (paper: negligible, 0)">
      <Real unit="rad" displayUnit="urad" min="0" max="0.001" start="0.0"/>
    </ScalarVariable>
    <!-- 10 -->
    <ScalarVariable name="mirror_jitter_rate" valueReference="9" causality="parameter" variability="fixed"
                    description="Rate at which the mirror jitter is drawn and held">
      <Real unit="Hz" min="0.01" max="10000" start="10.0"/>
    </ScalarVariable>
    <!-- 11 -->
    <ScalarVariable name="seed" valueReference="10" causality="parameter" variability="fixed"
                    description="Seed of the mirror jitter">
      <Integer min="0" max="2147483647" start="1"/>
    </ScalarVariable>
    <!-- 12 -->
    <ScalarVariable name="att_x" valueReference="11" causality="input" variability="continuous"
                    description="Platform attitude about x (from AttitudeControl)">
      <Real unit="rad" displayUnit="urad" start="0.0"/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="att_y" valueReference="12" causality="input" variability="continuous"
                    description="Platform attitude about y (from AttitudeControl)">
      <Real unit="rad" displayUnit="urad" start="0.0"/>
    </ScalarVariable>
    <!-- 14 -->
    <ScalarVariable name="detected" valueReference="13" causality="input" variability="discrete"
                    description="Own camera's detection (from AcquisitionCamera); its rising edge stops the scan">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- 15 -->
    <ScalarVariable name="target_x" valueReference="14" causality="input" variability="continuous"
                    description="Measured direction of the other spacecraft relative to the line of sight, x (camera centroid)">
      <Real unit="rad" displayUnit="urad" start="0.0"/>
    </ScalarVariable>
    <!-- 16 -->
    <ScalarVariable name="target_y" valueReference="15" causality="input" variability="continuous"
                    description="Measured direction of the other spacecraft relative to the line of sight, y (camera centroid)">
      <Real unit="rad" displayUnit="urad" start="0.0"/>
    </ScalarVariable>
    <!-- 17 -->
    <ScalarVariable name="point_x" valueReference="16" causality="output" variability="continuous"
                    description="Inertial line of sight, x: deflection + platform attitude + mirror jitter">
      <Real unit="rad" displayUnit="urad"/>
    </ScalarVariable>
    <!-- 18 -->
    <ScalarVariable name="point_y" valueReference="17" causality="output" variability="continuous"
                    description="Inertial line of sight, y">
      <Real unit="rad" displayUnit="urad"/>
    </ScalarVariable>
    <!-- 19 -->
    <ScalarVariable name="deflect_x" valueReference="18" causality="output" variability="continuous"
                    description="Mirror deflection relative to the nominal pointing, x">
      <Real unit="rad" displayUnit="urad"/>
    </ScalarVariable>
    <!-- 20 -->
    <ScalarVariable name="deflect_y" valueReference="19" causality="output" variability="continuous"
                    description="Mirror deflection relative to the nominal pointing, y">
      <Real unit="rad" displayUnit="urad"/>
    </ScalarVariable>
    <!-- 21 -->
    <ScalarVariable name="scanning" valueReference="20" causality="output" variability="discrete"
                    description="True while the spiral is being traced">
      <Boolean />
    </ScalarVariable>
    <!-- 22 -->
    <ScalarVariable name="scan_complete" valueReference="21" causality="output" variability="discrete"
                    description="Latched true once a scan reached R_uc without detection">
      <Boolean />
    </ScalarVariable>
    <!-- 23 -->
    <ScalarVariable name="scans" valueReference="22" causality="output" variability="discrete"
                    description="Number of scans completed without detection">
      <Integer />
    </ScalarVariable>
    <!-- 24 -->
    <ScalarVariable name="scan_radius_now" valueReference="23" causality="output" variability="continuous"
                    description="Current radius of the spiral (0 when not scanning)">
      <Real unit="rad" displayUnit="urad"/>
    </ScalarVariable>
    <!-- 25 -->
    <ScalarVariable name="pointed" valueReference="24" causality="output" variability="discrete"
                    description="True once the line of sight is on the measured direction">
      <Boolean />
    </ScalarVariable>
    <!-- 26 -->
    <ScalarVariable name="pointed_time" valueReference="25" causality="output" variability="discrete"
                    description="When the line of sight reached the measured direction; -1 before">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- 27 -->
    <ScalarVariable name="scan_limit" valueReference="26" causality="calculatedParameter" variability="fixed"
                    description="R_uc in use">
      <Real unit="rad" displayUnit="urad"/>
    </ScalarVariable>
    <!-- 28 -->
    <ScalarVariable name="scan_duration" valueReference="27" causality="calculatedParameter" variability="fixed"
                    description="Duration of one full scan from the centre to R_uc (exact arc length / gamma)">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- 29 -->
    <ScalarVariable name="revolutions" valueReference="28" causality="calculatedParameter" variability="fixed"
                    description="Turns of the spiral in one scan">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 30 -->
    <ScalarVariable name="target_time" valueReference="29" causality="input" variability="discrete"
                    description="Time of the line of sight the target was measured against (camera centroid_time); -1: unknown, the deflection when the detection arrives is used">
      <Real unit="s" min="-1" max="1e9" start="-1"/>
    </ScalarVariable>
    <!-- 31 -->
    <ScalarVariable name="detection_time" valueReference="30" causality="input" variability="discrete"
                    description="When the own camera detected (its detection_time): the re-orientation starts then; -1: unknown, when the detection arrives">
      <Real unit="s" min="-1" max="1e9" start="-1"/>
    </ScalarVariable>
    <!-- 32 -->
    <ScalarVariable name="point_time" valueReference="31" causality="output" variability="continuous"
                    description="The time point_x/point_y refer to (the mirror's time), so that a measurement made against this line of sight can carry it">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- 33 -->
    <ScalarVariable name="watch_x" valueReference="32" causality="parameter" variability="fixed"
                    description="A direction to watch, x (deflection coordinates): reach_time says when the deflection can first come within watch_reach of it">
      <Real unit="rad" displayUnit="urad" min="-0.01" max="0.01" start="0.0"/>
    </ScalarVariable>
    <!-- 34 -->
    <ScalarVariable name="watch_y" valueReference="33" causality="parameter" variability="fixed"
                    description="A direction to watch, y (deflection coordinates)">
      <Real unit="rad" displayUnit="urad" min="-0.01" max="0.01" start="0.0"/>
    </ScalarVariable>
    <!-- 35 -->
    <ScalarVariable name="watch_reach" valueReference="34" causality="parameter" variability="fixed"
                    description="How near the watched direction counts for reach_time; 0: no watch (reach_time is always the current time)">
      <Real unit="rad" displayUnit="urad" min="0" max="0.01" start="0.0"/>
    </ScalarVariable>
    <!-- 36 -->
    <ScalarVariable name="reach_time" valueReference="35" causality="output" variability="discrete"
                    description="The earliest time from now on at which the deflection can lie within watch_reach of (watch_x, watch_y), or at which the mirror's motion changes (a scan ends, the re-pointing), whichever is first; the current time if it may now, or without a watch; the largest double if never. A master may take one step up to it without the deflection coming that near">
      <Real unit="s"/>
    </ScalarVariable>
  </ModelVariables>

  <ModelStructure>
    <Outputs>
      <Unknown index="17" dependencies="12"/>
      <Unknown index="18" dependencies="13"/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="20" dependencies=""/>
      <Unknown index="21" dependencies=""/>
      <Unknown index="22" dependencies=""/>
      <Unknown index="23" dependencies=""/>
      <Unknown index="24" dependencies=""/>
      <Unknown index="25" dependencies=""/>
      <Unknown index="26" dependencies=""/>
      <Unknown index="32" dependencies=""/>
      <Unknown index="36" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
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
      <Unknown index="36"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
