#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# ntoa-robot's command line: --help works, the JSON on stdout is pure JSON with every joint, and every
# refusal (a joint the firmware cannot represent, a chain that does not connect, bad options) exits 2 with
# one line naming the joint or option; the block it writes is a scenario ntoa-sim runs. Usage:
# robot_cli_test.sh <ntoa-robot> <tests/support/urdf> <ntoa-sim>
set -u
robot=$1
urdf_dir=$2
sim=$3
# shellcheck source=check_lib.sh
. "$(dirname "$0")/check_lib.sh"
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT

out=$("$robot" --help 2>&1); rc=$?
if [ "$rc" -eq 0 ] && grep -q "Usage:" <<<"$out" && grep -q -- "--tip" <<<"$out"; then pass "--help"; else fail "--help: rc=$rc"; fi

if "$robot" "$urdf_dir/panda.urdf" --base base_link --tip flange > "$scratch/panda.json" 2> "$scratch/err" &&
   python3 -c "import json,sys; r=json.load(open(sys.argv[1]))['robot']; assert len(r['joints'])==7 and r['convention']=='modified' and len(r['links'])==6" "$scratch/panda.json" &&
   [ ! -s "$scratch/err" ]; then
  pass "stdout: pure JSON robot block, 7 joints"
else
  fail "stdout JSON: $(cat "$scratch/err")"
fi
if "$robot" "$urdf_dir/ur5e.urdf" --base base_link_inertia --tip wrist_3_tip --json "$scratch/ur5e.json" --header "$scratch/ur5e.hpp" 2>/dev/null &&
   grep -q "RobotSpec<6, 5> kUr5eSpec" "$scratch/ur5e.hpp" && grep -q "using Ur5eModel = " "$scratch/ur5e.hpp" && grep -q "Ur5eModel<Scalar> ur5e_model()" "$scratch/ur5e.hpp" && python3 -c "import json,sys; json.load(open(sys.argv[1]))" "$scratch/ur5e.json"; then
  pass "--json and --header written"
else
  fail "--json/--header"
fi

# The block is a scenario: alone (the default theta(0) and circle), and with a pose task around an obstacle
# (the importer's frames are not the data sheet's, so this is the URDF's arm, not the built-in Panda).
if "$sim" run --scenario "$scratch/panda.json" --json - > "$scratch/alone.json" 2> "$scratch/err" &&
   python3 -c "import json,sys; r=json.load(open(sys.argv[1])); assert r['outcome']=='ok' and r['joints']==7, r" "$scratch/alone.json"; then
  pass "the robot block alone is a scenario ntoa-sim runs"
else
  fail "the robot block alone: $(tail -1 "$scratch/err")"
fi
python3 - "$scratch/panda.json" "$scratch/panda_pose.json" <<'PY'
import json, math, sys
scene = json.load(open(sys.argv[1]))
scene.update({"theta0_rad": [0, -math.pi / 4, 0, -3 * math.pi / 4, 0, math.pi / 2, math.pi / 4], "task": "pose",
              "path": {"radius_m": 0.1}, "obstacles": [{"type": "point", "position_m": [-0.002, 0.074, 0.67]}]})
json.dump(scene, open(sys.argv[2], "w"))
PY
if "$sim" run --scenario "$scratch/panda_pose.json" --mode discrete --json - > "$scratch/pose.json" 2> "$scratch/err" &&
   python3 -c "import json,sys; r=json.load(open(sys.argv[1])); assert r['outcome']=='ok' and r['task']=='pose' and r['min_distance_m']>0.05 and max(r['mav_orientation_error_rad'])<1e-5, r" "$scratch/pose.json"; then
  pass "the imported Panda runs a pose task past an obstacle at 1 kHz"
else
  fail "imported Panda pose task: $(tail -1 "$scratch/err") $(head -c 400 "$scratch/pose.json")"
fi

# A chain with one joint changed at a time.
chain() {  # chain FILE JOINT_TYPE LIMIT_ELEMENT
  cat > "$1" <<URDF
<robot name="t"><link name="base"/><link name="a"/><link name="b"/><link name="side"/>
<joint name="first" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="0" velocity="1"/></joint>
<joint name="second" type="$2"><parent link="a"/><child link="b"/><origin xyz="0 0 0.3"/><axis xyz="0 1 0"/>$3</joint>
<joint name="branch" type="fixed"><parent link="base"/><child link="side"/></joint>
</robot>
URDF
}
limit='<limit lower="-1" upper="1" effort="0" velocity="1"/>'
chain "$scratch/prismatic.urdf" prismatic "$limit"
chain "$scratch/continuous.urdf" continuous ""
chain "$scratch/no_limit.urdf" revolute ""
chain "$scratch/inverted.urdf" revolute '<limit lower="1" upper="-1" effort="0" velocity="1"/>'
chain "$scratch/still.urdf" revolute '<limit lower="-1" upper="1" effort="0" velocity="0"/>'
chain "$scratch/good.urdf" revolute "$limit"
echo "not xml" > "$scratch/garbage.urdf"
chain "$scratch/no_velocity.urdf" revolute '<limit lower="-1" upper="1" effort="0"/>'
# Nearly parallel axes (a rounded rpy): the DH common normal would lie kilometres away.
sed 's|<axis xyz="0 1 0"/>|<axis xyz="0.000001 0 1"/>|; s|<origin xyz="0 0 0.3"/>|<origin xyz="0.3 0 0"/>|' "$scratch/good.urdf" > "$scratch/near_parallel.urdf"
# A tool at pitch -pi/2 (UR's flange rotation): roll and yaw are one axis there; the JSON's rpy must rebuild it.
# Six joints about the base z axis (the tools take 6 to 8), so every DH frame at q = 0 is the base.
z_joints() {
  local parent=base k
  for k in 1 2 3 4 5; do
    printf '%s' "<link name=\"z$k\"/><joint name=\"z$k\" type=\"revolute\"><parent link=\"$parent\"/><child link=\"z$k\"/><axis xyz=\"0 0 1\"/>$limit</joint>"
    parent=z$k
  done
}
sed 's|<joint name="branch" type="fixed"><parent link="base"/><child link="side"/></joint>|<joint name="tool" type="fixed"><parent link="a"/><child link="side"/><origin rpy="0 -1.5707963267948966 -1.5707963267948966"/></joint>|; s|<joint name="first" type="revolute"><parent link="base"/>|<joint name="first" type="revolute"><parent link="z5"/>|' "$scratch/good.urdf" |
  sed "s|<link name=\"base\"/>|<link name=\"base\"/>$(z_joints)|" > "$scratch/gimbal.urdf"
expect_usage_error "joint second: only revolute joints are supported" "$robot" "$scratch/prismatic.urdf" --base base --tip b
expect_usage_error "joint second: continuous, so it has no position limits" "$robot" "$scratch/continuous.urdf" --base base --tip b
expect_usage_error "not a URDF robot description (urdfdom: Joint \[second\] is of type REVOLUTE but it does not specify limits; " "$robot" "$scratch/no_limit.urdf" --base base --tip b
expect_usage_error "joint second: limit lower must be below upper" "$robot" "$scratch/inverted.urdf" --base base --tip b
expect_usage_error "joint second: limit velocity must be positive" "$robot" "$scratch/still.urdf" --base base --tip b
expect_usage_error "Could not parse limit element for joint \[second\]" "$robot" "$scratch/no_velocity.urdf" --base base --tip b
expect_usage_error "joints first and second: axes nearly parallel (1e-06 rad apart)" "$robot" "$scratch/near_parallel.urdf" --base base --tip b
# One joint about the base z axis: the last DH frame is the base at q = 0, so the tool is the tip's rotation.
if "$robot" "$scratch/gimbal.urdf" --base base --tip side > "$scratch/gimbal.json" 2>/dev/null && python3 - "$scratch/gimbal.json" <<'PY'
import json, math, sys
def rpy(r, p, y):
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return [[cy*cp, cy*sp*sr - sy*cr, cy*sp*cr + sy*sr], [sy*cp, sy*sp*sr + cy*cr, sy*sp*cr - cy*sr], [-sp, cp*sr, cp*cr]]
robot = json.load(open(sys.argv[1]))["robot"]
got, want = rpy(*robot["tool"]["rpy_rad"]), rpy(0, -math.pi / 2, -math.pi / 2)
assert len(robot["joints"]) == 6 and all(j["theta_offset_rad"] == 0 for j in robot["joints"]) and robot["base"]["rpy_rad"] == [0, 0, 0]
assert max(abs(got[a][b] - want[a][b]) for a in range(3) for b in range(3)) < 1e-12, (got, want)
PY
then pass "tool at pitch -pi/2: the JSON's rpy rebuilds it"; else fail "tool at pitch -pi/2: the JSON's rpy does not rebuild it"; fi
expect_usage_error "has 2 revolute joints; the tools take 6 to 8" "$robot" "$scratch/good.urdf" --base base --tip b
expect_usage_error "does not reach 'a' (base and tip do not connect)" "$robot" "$scratch/good.urdf" --base a --tip side
expect_usage_error "--tip: no link 'nowhere'" "$robot" "$scratch/good.urdf" --base base --tip nowhere
expect_usage_error "not a URDF robot description (urdfdom: Error document empty.)" "$robot" "$scratch/garbage.urdf" --base base --tip b
expect_usage_error "--tip is required" "$robot" "$scratch/good.urdf" --base base
expect_usage_error "--name: '9lives' is not a C++ identifier" "$robot" "$scratch/good.urdf" --base base --tip b --name 9lives
expect_usage_error "--max-acceleration: 0 is not in" "$robot" "$scratch/good.urdf" --base base --tip b --max-acceleration 0
expect_usage_error "--json: cannot write into '/nonexistent'" "$robot" "$scratch/good.urdf" --base base --tip b --json /nonexistent/r.json
expect_usage_error "File does not exist" "$robot" "$scratch/none.urdf" --base base --tip b
finish
