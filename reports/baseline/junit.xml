<?xml version='1.0' encoding='utf-8'?>
<testsuites name="oisi-verif" tests="21" failures="3" errors="0" time="42.292">
  <testsuite name="oisi-verif requirements" tests="21" failures="3" errors="0" skipped="0" time="42.292" timestamp="2026-12-14T00:29:08+00:00">
    <properties>
      <property name="profile" value="ci" />
      <property name="seed" value="0" />
      <property name="version" value="0.1.0" />
      <property name="executor" value="process" />
      <property name="workers" value="2" />
      <property name="runs_executed" value="279" />
    </properties>
    <testcase classname="requirements.analysis" name="OISI-001: Passive-interface misalignment tolerance (analysis)" time="0.044">
      <properties>
        <property name="uid" value="OISI-001" />
        <property name="verdict" value="PASS" />
        <property name="margin" value="0.9037624841618985" />
        <property name="value" value="27.9037624841619" />
        <property name="threshold" value="27.0" />
        <property name="comparator" value="&gt;=" />
        <property name="unit" value="mm" />
        <property name="method" value="analysis" />
        <property name="quantifier" value="value" />
        <property name="runs" value="1" />
        <property name="errors" value="0" />
        <property name="criterion" value="value: r_a_mm &gt;= 27 mm" />
        <property name="evidence" value="mcap/OISI-001-worst.mcap" />
      </properties>
      <system-out>The passive interface shall accept a radial misalignment of the mating active interface of at least 27 mm, by the closed-form analysis of eq (2).
value: r_a_mm &gt;= 27 mm: value 27.9037624841619 mm, margin 0.9037624841618985 mm over 1 runs
replay: oisi-verif simulate scenarios/interface_design.yml --json --set seed=0</system-out>
    </testcase>
    <testcase classname="requirements.test" name="OISI-002: Passive-interface misalignment tolerance (simulated docking)" time="2.064">
      <properties>
        <property name="uid" value="OISI-002" />
        <property name="verdict" value="PASS" />
        <property name="margin" value="0.7734375" />
        <property name="value" value="27.7734375" />
        <property name="threshold" value="27.0" />
        <property name="comparator" value="&gt;=" />
        <property name="unit" value="mm" />
        <property name="method" value="test" />
        <property name="quantifier" value="extent" />
        <property name="runs" value="77" />
        <property name="errors" value="0" />
        <property name="criterion" value="extent: inscribed_radius_mm &gt;= 27 mm" />
        <property name="evidence" value="mcap/OISI-002-worst.mcap" />
      </properties>
      <system-out>The active interface shall dock on the passive interface from any lateral offset of up to 27 mm in any direction, in a docking trial of the paper's kind.
extent: inscribed_radius_mm &gt;= 27 mm: value 27.7734375 mm, margin 0.7734375 mm over 77 runs
replay: oisi-verif simulate scenarios/interface_tolerance_passive.yml --json --set offset_mm=27.7734375 --set offset_dir_deg=0.0 --set seed=0</system-out>
    </testcase>
    <testcase classname="requirements.analysis" name="OISI-003: Lightweight-interface misalignment tolerance (analysis)" time="0.000">
      <properties>
        <property name="uid" value="OISI-003" />
        <property name="verdict" value="PASS" />
        <property name="margin" value="0.5" />
        <property name="value" value="17.5" />
        <property name="threshold" value="17.0" />
        <property name="comparator" value="&gt;=" />
        <property name="unit" value="mm" />
        <property name="method" value="analysis" />
        <property name="quantifier" value="value" />
        <property name="runs" value="1" />
        <property name="errors" value="0" />
        <property name="criterion" value="value: r_b_mm &gt;= 17 mm" />
        <property name="evidence" value="mcap/OISI-003-worst.mcap" />
      </properties>
      <system-out>The lightweight interface shall accept a radial misalignment of the mating active interface of at least 17 mm, by the closed-form analysis of eq (4).
value: r_b_mm &gt;= 17 mm: value 17.5 mm, margin 0.5 mm over 1 runs
replay: oisi-verif simulate scenarios/interface_design.yml --json --set seed=0</system-out>
    </testcase>
    <testcase classname="requirements.test" name="OISI-004: Lightweight-interface misalignment tolerance (simulated docking)" time="0.767">
      <properties>
        <property name="uid" value="OISI-004" />
        <property name="verdict" value="FAIL" />
        <property name="margin" value="-12.60546875" />
        <property name="value" value="4.39453125" />
        <property name="threshold" value="17.0" />
        <property name="comparator" value="&gt;=" />
        <property name="unit" value="mm" />
        <property name="method" value="test" />
        <property name="quantifier" value="extent" />
        <property name="runs" value="77" />
        <property name="errors" value="0" />
        <property name="criterion" value="extent: inscribed_radius_mm &gt;= 17 mm" />
        <property name="evidence" value="mcap/OISI-004-worst.mcap; mcap/OISI-004-counterexample.mcap" />
      </properties>
      <failure type="FAIL" message="margin -12.60546875 mm &lt; 0">extent: inscribed_radius_mm &gt;= 17 mm: value 4.39453125 mm, margin -12.60546875 mm over 77 runs
replay: oisi-verif simulate scenarios/interface_tolerance_lightweight.yml --json --set offset_mm=4.5703125 --set offset_dir_deg=45.0 --set seed=0</failure>
      <system-out>The active interface shall dock on the lightweight interface from any lateral offset of up to 17 mm in any direction, in a docking trial of the paper's kind.
extent: inscribed_radius_mm &gt;= 17 mm: value 4.39453125 mm, margin -12.60546875 mm over 77 runs
replay: oisi-verif simulate scenarios/interface_tolerance_lightweight.yml --json --set offset_mm=4.5703125 --set offset_dir_deg=45.0 --set seed=0</system-out>
    </testcase>
    <testcase classname="requirements.test" name="OISI-005: Rotational tolerance (simulated docking)" time="0.635">
      <properties>
        <property name="uid" value="OISI-005" />
        <property name="verdict" value="PASS" />
        <property name="margin" value="12.78515625" />
        <property name="value" value="24.78515625" />
        <property name="threshold" value="12.0" />
        <property name="comparator" value="&gt;=" />
        <property name="unit" value="deg" />
        <property name="method" value="test" />
        <property name="quantifier" value="extent" />
        <property name="runs" value="23" />
        <property name="errors" value="0" />
        <property name="criterion" value="extent: yaw_tolerance_deg &gt;= 12 deg" />
        <property name="evidence" value="mcap/OISI-005-worst.mcap" />
      </properties>
      <system-out>The active interface shall dock on the passive interface from any yaw error of up to 12 deg at zero lateral offset.
extent: yaw_tolerance_deg &gt;= 12 deg: value 24.78515625 deg, margin 12.78515625 deg over 23 runs
replay: oisi-verif simulate scenarios/interface_rotation_passive.yml --json --set yaw_deg=24.78515625 --set seed=0</system-out>
    </testcase>
    <testcase classname="requirements.test" name="OISI-006: Lower peak Z contact force with compliant docking" time="3.548">
      <properties>
        <property name="uid" value="OISI-006" />
        <property name="verdict" value="PASS" />
        <property name="margin" value="51.45029185848706" />
        <property name="value" value="71.45029185848706" />
        <property name="threshold" value="20.0" />
        <property name="comparator" value="&gt;=" />
        <property name="unit" value="%" />
        <property name="method" value="test" />
        <property name="quantifier" value="paired_ratio" />
        <property name="runs" value="16" />
        <property name="errors" value="0" />
        <property name="criterion" value="paired_ratio: peak_fz_N &gt;= 20 %" />
        <property name="evidence" value="mcap/OISI-006-worst.mcap; mcap/OISI-006-worst-baseline.mcap" />
      </properties>
      <system-out>Over the pose-error envelope (X and Y errors up to 10 mm, yaw up to 5 deg), compliant docking (eqs 6-7) shall lower the peak Z contact force by at least 20 % compared with Cartesian impedance control of the same arm, at every pose error.
paired_ratio: peak_fz_N &gt;= 20 %: value 71.45029185848706 %, margin 51.45029185848706 % over 16 runs
replay: oisi-verif simulate scenarios/dock_compliant.yml --json --set x_error_mm=0.0 --set y_error_mm=10.0 --set yaw_error_deg=0.0 --set seed=843805826
1 pair(s) with a zero reference metric left out (ratio undefined), e.g. {'x_error_mm': 0.0, 'y_error_mm': 0.0, 'yaw_error_deg': 0.0}</system-out>
    </testcase>
    <testcase classname="requirements.test" name="OISI-007: Vision pose error over the operating envelope" time="0.498">
      <properties>
        <property name="uid" value="OISI-007" />
        <property name="verdict" value="PASS" />
        <property name="margin" value="1.792099216281405" />
        <property name="value" value="0.20790078371859505" />
        <property name="threshold" value="2.0" />
        <property name="comparator" value="&lt;" />
        <property name="unit" value="mm" />
        <property name="method" value="test" />
        <property name="quantifier" value="forall" />
        <property name="runs" value="15" />
        <property name="errors" value="0" />
        <property name="criterion" value="forall: pos_error_mm &lt; 2 mm" />
        <property name="evidence" value="mcap/OISI-007-worst.mcap" />
      </properties>
      <system-out>In a dark scene lit by the active interface's LED, the stereo vision system shall estimate the module position with an error below 2 mm over the operating envelope (0.1-0.5 m, lateral offset up to 40 mm, tilt up to 30 deg).
forall: pos_error_mm &lt; 2 mm: value 0.20790078371859505 mm, margin 1.792099216281405 mm over 15 runs
replay: oisi-verif simulate scenarios/vision_envelope.yml --json --set lateral_dir_deg=283.58571020160406 --set tilt_deg=25.280093899299562 --set distance_m=0.5 --set tilt_axis_deg=268.4398821583146 --set lateral_mm=21.91234183869781 --set seed=1744475759</system-out>
    </testcase>
    <testcase classname="requirements.test" name="OISI-008: Lock sequence completes" time="0.170">
      <properties>
        <property name="uid" value="OISI-008" />
        <property name="verdict" value="PASS" />
        <property name="margin" value="0.0" />
        <property name="value" value="1.0" />
        <property name="threshold" value="1.0" />
        <property name="comparator" value="&gt;=" />
        <property name="unit" value="1" />
        <property name="method" value="test" />
        <property name="quantifier" value="value" />
        <property name="runs" value="1" />
        <property name="errors" value="0" />
        <property name="criterion" value="value: lock_sequence_ok &gt;= 1 1" />
        <property name="evidence" value="mcap/OISI-008-worst.mcap" />
      </properties>
      <system-out>On a lock command the locking module shall run through extraction, maintenance and contraction and hold the interfaces with at least 90 % of the 200 N design preload.
value: lock_sequence_ok &gt;= 1 1: value 1.0 1, margin 0.0 1 over 1 runs
replay: oisi-verif simulate scenarios/interface_lock.yml --json --set seed=0</system-out>
    </testcase>
    <testcase classname="requirements.test" name="OISI-009: Unlock by the passive side after an active-side failure" time="0.000">
      <properties>
        <property name="uid" value="OISI-009" />
        <property name="verdict" value="PASS" />
        <property name="margin" value="0.0" />
        <property name="value" value="1.0" />
        <property name="threshold" value="1.0" />
        <property name="comparator" value="&gt;=" />
        <property name="unit" value="1" />
        <property name="method" value="test" />
        <property name="quantifier" value="value" />
        <property name="runs" value="1" />
        <property name="errors" value="0" />
        <property name="criterion" value="value: recovered &gt;= 1 1" />
        <property name="evidence" value="mcap/OISI-009-worst.mcap" />
      </properties>
      <system-out>If the active side's motor fails while locked, reverse rotation on the passive side shall release the lock.
value: recovered &gt;= 1 1: value 1.0 1, margin 0.0 1 over 1 runs
replay: oisi-verif simulate scenarios/interface_lock.yml --json --set seed=0</system-out>
    </testcase>
    <testcase classname="requirements.inspection" name="OISI-010: Active interface diameter within Table II" time="0.000">
      <properties>
        <property name="uid" value="OISI-010" />
        <property name="verdict" value="PASS" />
        <property name="margin" value="0.0" />
        <property name="value" value="95.0" />
        <property name="threshold" value="95.0" />
        <property name="comparator" value="&lt;=" />
        <property name="unit" value="mm" />
        <property name="method" value="inspection" />
        <property name="quantifier" value="value" />
        <property name="runs" value="1" />
        <property name="errors" value="0" />
        <property name="criterion" value="value: diameter_mm &lt;= 95 mm" />
        <property name="evidence" value="mcap/OISI-010-worst.mcap" />
      </properties>
      <system-out>The guide ring of the active interface shall fit within the 95 mm diameter of the active interface given in Table II.
value: diameter_mm &lt;= 95 mm: value 95.0 mm, margin 0.0 mm over 1 runs
replay: oisi-verif simulate scenarios/interface_design.yml --json --set seed=0</system-out>
    </testcase>
    <testcase classname="requirements.inspection" name="OISI-011: Active interface mass within Table II" time="0.000">
      <properties>
        <property name="uid" value="OISI-011" />
        <property name="verdict" value="PASS" />
        <property name="margin" value="0.0" />
        <property name="value" value="1.0" />
        <property name="threshold" value="1.0" />
        <property name="comparator" value="&lt;=" />
        <property name="unit" value="kg" />
        <property name="method" value="inspection" />
        <property name="quantifier" value="value" />
        <property name="runs" value="1" />
        <property name="errors" value="0" />
        <property name="criterion" value="value: m_active_kg &lt;= 1 kg" />
        <property name="evidence" value="mcap/OISI-011-worst.mcap" />
      </properties>
      <system-out>The active interface shall have a mass of at most 1.0 kg.
value: m_active_kg &lt;= 1 kg: value 1.0 kg, margin 0.0 kg over 1 runs
replay: oisi-verif simulate scenarios/interface_design.yml --json --set seed=0</system-out>
    </testcase>
    <testcase classname="requirements.inspection" name="OISI-012: Passive interface mass within Table II" time="0.000">
      <properties>
        <property name="uid" value="OISI-012" />
        <property name="verdict" value="PASS" />
        <property name="margin" value="0.0" />
        <property name="value" value="0.35" />
        <property name="threshold" value="0.35" />
        <property name="comparator" value="&lt;=" />
        <property name="unit" value="kg" />
        <property name="method" value="inspection" />
        <property name="quantifier" value="value" />
        <property name="runs" value="1" />
        <property name="errors" value="0" />
        <property name="criterion" value="value: m_passive_kg &lt;= 0.35 kg" />
        <property name="evidence" value="mcap/OISI-012-worst.mcap" />
      </properties>
      <system-out>The passive interface shall have a mass of at most 0.35 kg.
value: m_passive_kg &lt;= 0.35 kg: value 0.35 kg, margin 0.0 kg over 1 runs
replay: oisi-verif simulate scenarios/interface_design.yml --json --set seed=0</system-out>
    </testcase>
    <testcase classname="requirements.inspection" name="OISI-013: Lightweight interface mass within Table II" time="0.000">
      <properties>
        <property name="uid" value="OISI-013" />
        <property name="verdict" value="PASS" />
        <property name="margin" value="0.0" />
        <property name="value" value="0.08" />
        <property name="threshold" value="0.08" />
        <property name="comparator" value="&lt;=" />
        <property name="unit" value="kg" />
        <property name="method" value="inspection" />
        <property name="quantifier" value="value" />
        <property name="runs" value="1" />
        <property name="errors" value="0" />
        <property name="criterion" value="value: m_lightweight_kg &lt;= 0.08 kg" />
        <property name="evidence" value="mcap/OISI-013-worst.mcap" />
      </properties>
      <system-out>The lightweight interface shall have a mass of at most 0.08 kg.
value: m_lightweight_kg &lt;= 0.08 kg: value 0.08 kg, margin 0.0 kg over 1 runs
replay: oisi-verif simulate scenarios/interface_design.yml --json --set seed=0</system-out>
    </testcase>
    <testcase classname="requirements.inspection" name="OISI-014: Active interface height within Table II" time="0.000">
      <properties>
        <property name="uid" value="OISI-014" />
        <property name="verdict" value="PASS" />
        <property name="margin" value="0.0" />
        <property name="value" value="86.0" />
        <property name="threshold" value="86.0" />
        <property name="comparator" value="&lt;=" />
        <property name="unit" value="mm" />
        <property name="method" value="inspection" />
        <property name="quantifier" value="value" />
        <property name="runs" value="1" />
        <property name="errors" value="0" />
        <property name="criterion" value="value: height_mm &lt;= 86 mm" />
        <property name="evidence" value="mcap/OISI-014-worst.mcap" />
      </properties>
      <system-out>The active interface shall be at most 86 mm high.
value: height_mm &lt;= 86 mm: value 86.0 mm, margin 0.0 mm over 1 runs
replay: oisi-verif simulate scenarios/interface_design.yml --json --set seed=0</system-out>
    </testcase>
    <testcase classname="requirements.analysis" name="OISI-015: Numerical convergence of the verified metrics" time="2.394">
      <properties>
        <property name="uid" value="OISI-015" />
        <property name="verdict" value="FAIL" />
        <property name="margin" value="-1.7079580314859246" />
        <property name="value" value="2.7079580314859246" />
        <property name="threshold" value="1.0" />
        <property name="comparator" value="&lt;" />
        <property name="unit" value="%" />
        <property name="method" value="analysis" />
        <property name="quantifier" value="convergence" />
        <property name="runs" value="56" />
        <property name="errors" value="0" />
        <property name="criterion" value="convergence: relative_change &lt; 1 %" />
        <property name="evidence" value="" />
      </properties>
      <failure type="FAIL" message="margin -1.7079580314859246 % &lt; 0">convergence: relative_change &lt; 1 %: value 2.7079580314859246 %, margin -1.7079580314859246 % over 56 runs
replay: oisi-verif verify --req OISI-006 --req OISI-015
OISI-002: boundary along the worst ray 27.9025 mm at the step, 27.9025 mm at half the step
OISI-004: boundary along the worst ray 4.5322 mm at the step, 4.5322 mm at half the step
OISI-005: boundary along the worst ray 24.8387 deg at the step, 24.7701 deg at half the step
OISI-006: peak_fz_N of dock_compliant.yml: 15.1278 at the step, 15.4925 at half the step
OISI-006: peak_fz_N of dock_impedance.yml: 52.9876 at the step, 54.4625 at half the step
OISI-006: reduction 71.45 % at the step, 71.55 % at half the step</failure>
      <system-out>Halving the co-simulation base step shall change each metric verified by simulation by less than 1 %, at the requirement's worst case.
convergence: relative_change &lt; 1 %: value 2.7079580314859246 %, margin -1.7079580314859246 % over 56 runs
replay: oisi-verif verify --req OISI-006 --req OISI-015
OISI-002: boundary along the worst ray 27.9025 mm at the step, 27.9025 mm at half the step
OISI-004: boundary along the worst ray 4.5322 mm at the step, 4.5322 mm at half the step
OISI-005: boundary along the worst ray 24.8387 deg at the step, 24.7701 deg at half the step
OISI-006: peak_fz_N of dock_compliant.yml: 15.1278 at the step, 15.4925 at half the step
OISI-006: peak_fz_N of dock_impedance.yml: 52.9876 at the step, 54.4625 at half the step
OISI-006: reduction 71.45 % at the step, 71.55 % at half the step</system-out>
    </testcase>
    <testcase classname="requirements.analysis" name="OISI-016: Compliant loop gain margin" time="0.212">
      <properties>
        <property name="uid" value="OISI-016" />
        <property name="verdict" value="FAIL" />
        <property name="margin" value="-0.5318564892959863" />
        <property name="value" value="5.468143510704014" />
        <property name="threshold" value="6.0" />
        <property name="comparator" value="&gt;=" />
        <property name="unit" value="dB" />
        <property name="method" value="analysis" />
        <property name="quantifier" value="value" />
        <property name="runs" value="1" />
        <property name="errors" value="0" />
        <property name="criterion" value="value: gain_margin_db &gt;= 6 dB" />
        <property name="evidence" value="mcap/OISI-016-worst.mcap" />
      </properties>
      <failure type="FAIL" message="margin -0.5318564892959863 dB &lt; 0">value: gain_margin_db &gt;= 6 dB: value 5.468143510704014 dB, margin -0.5318564892959863 dB over 1 runs
replay: oisi-verif simulate scenarios/control_loop_margins.yml --json --set seed=0</failure>
      <system-out>The compliant docking loop along Z shall keep a gain margin of at least 6 dB at every contact stiffness from 1e3 to 1e9 N/m.
value: gain_margin_db &gt;= 6 dB: value 5.468143510704014 dB, margin -0.5318564892959863 dB over 1 runs
replay: oisi-verif simulate scenarios/control_loop_margins.yml --json --set seed=0</system-out>
    </testcase>
    <testcase classname="requirements.analysis" name="OISI-017: Compliant loop phase margin" time="0.000">
      <properties>
        <property name="uid" value="OISI-017" />
        <property name="verdict" value="PASS" />
        <property name="margin" value="9.589937906961666" />
        <property name="value" value="54.589937906961666" />
        <property name="threshold" value="45.0" />
        <property name="comparator" value="&gt;=" />
        <property name="unit" value="deg" />
        <property name="method" value="analysis" />
        <property name="quantifier" value="value" />
        <property name="runs" value="1" />
        <property name="errors" value="0" />
        <property name="criterion" value="value: phase_margin_deg &gt;= 45 deg" />
        <property name="evidence" value="mcap/OISI-017-worst.mcap" />
      </properties>
      <system-out>The compliant docking loop along Z shall keep a phase margin of at least 45 deg at every contact stiffness from 1e3 to 1e9 N/m.
value: phase_margin_deg &gt;= 45 deg: value 54.589937906961666 deg, margin 9.589937906961666 deg over 1 runs
replay: oisi-verif simulate scenarios/control_loop_margins.yml --json --set seed=0</system-out>
    </testcase>
    <testcase classname="requirements.test" name="OISI-020: Crawling robot reaches its goal" time="18.738">
      <properties>
        <property name="uid" value="OISI-020" />
        <property name="verdict" value="PASS" />
        <property name="margin" value="0.0" />
        <property name="value" value="1.0" />
        <property name="threshold" value="1.0" />
        <property name="comparator" value="&gt;=" />
        <property name="unit" value="1" />
        <property name="method" value="test" />
        <property name="quantifier" value="forall" />
        <property name="runs" value="15" />
        <property name="errors" value="0" />
        <property name="criterion" value="forall: reached &gt;= 1 1" />
        <property name="evidence" value="mcap/OISI-020-worst.mcap" />
      </properties>
      <system-out>The four-armed robot shall reach its goal on the truss for every warehouse pose and goal of the crawl envelope.
forall: reached &gt;= 1 1: value 1.0 1, margin 0.0 1 over 15 runs
replay: oisi-verif simulate scenarios/crawl_campaign.yml --json --set warehouse_x_m=5.75 --set warehouse_y_m=3.6 --set warehouse_yaw_deg=0.0 --set goal_i=20 --set goal_j=8 --set seed=0</system-out>
    </testcase>
    <testcase classname="requirements.test" name="OISI-021: Crawling clearance to the warehouse" time="4.308">
      <properties>
        <property name="uid" value="OISI-021" />
        <property name="verdict" value="PASS" />
        <property name="margin" value="0.037262557001845664" />
        <property name="value" value="0.037262557001845664" />
        <property name="threshold" value="0.0" />
        <property name="comparator" value="&gt;=" />
        <property name="unit" value="m" />
        <property name="method" value="test" />
        <property name="quantifier" value="forall" />
        <property name="runs" value="15" />
        <property name="errors" value="0" />
        <property name="criterion" value="forall: min_clearance_m &gt;= 0 m" />
        <property name="evidence" value="mcap/OISI-021-worst.mcap" />
      </properties>
      <system-out>While crawling, the robot's body envelope shall keep a non-negative clearance to the module warehouse.
forall: min_clearance_m &gt;= 0 m: value 0.037262557001845664 m, margin 0.037262557001845664 m over 15 runs
replay: oisi-verif simulate scenarios/crawl_campaign.yml --json --set goal_i=20 --set warehouse_yaw_deg=0.2804881925948179 --set warehouse_y_m=3.70534836800509 --set warehouse_x_m=5.82544320493682 --set goal_j=8 --set seed=0</system-out>
    </testcase>
    <testcase classname="requirements.test" name="OISI-022: Three branches attached while crawling" time="4.500">
      <properties>
        <property name="uid" value="OISI-022" />
        <property name="verdict" value="PASS" />
        <property name="margin" value="0.0" />
        <property name="value" value="3.0" />
        <property name="threshold" value="3.0" />
        <property name="comparator" value="&gt;=" />
        <property name="unit" value="1" />
        <property name="method" value="test" />
        <property name="quantifier" value="forall" />
        <property name="runs" value="15" />
        <property name="errors" value="0" />
        <property name="criterion" value="forall: min_attached &gt;= 3 1" />
        <property name="evidence" value="mcap/OISI-022-worst.mcap" />
      </properties>
      <system-out>While crawling, at least three of the four branches shall be attached to the truss at every instant.
forall: min_attached &gt;= 3 1: value 3.0 1, margin 0.0 1 over 15 runs
replay: oisi-verif simulate scenarios/crawl_campaign.yml --json --set warehouse_x_m=5.75 --set warehouse_y_m=3.6 --set warehouse_yaw_deg=0.0 --set goal_i=20 --set goal_j=8 --set seed=0</system-out>
    </testcase>
    <testcase classname="requirements.test" name="OISI-023: Branch joints within their limits while crawling" time="4.415">
      <properties>
        <property name="uid" value="OISI-023" />
        <property name="verdict" value="PASS" />
        <property name="margin" value="17.158513983190314" />
        <property name="value" value="17.158513983190314" />
        <property name="threshold" value="0.0" />
        <property name="comparator" value="&gt;" />
        <property name="unit" value="deg" />
        <property name="method" value="test" />
        <property name="quantifier" value="forall" />
        <property name="runs" value="15" />
        <property name="errors" value="0" />
        <property name="criterion" value="forall: min_limit_margin_deg &gt; 0 deg" />
        <property name="evidence" value="mcap/OISI-023-worst.mcap" />
      </properties>
      <system-out>While crawling, every branch joint shall stay within its limits.
forall: min_limit_margin_deg &gt; 0 deg: value 17.158513983190314 deg, margin 17.158513983190314 deg over 15 runs
replay: oisi-verif simulate scenarios/crawl_campaign.yml --json --set warehouse_x_m=7.0 --set warehouse_y_m=3.6 --set warehouse_yaw_deg=0.0 --set goal_i=20 --set goal_j=8 --set seed=0</system-out>
    </testcase>
  </testsuite>
</testsuites>