"""A fleet of N robots from one file (``params/fleet.yaml``): validation, and the per-robot launch
file and rviz config generated from it (roslaunch has no loops). ROS-free.

The generated launch file is an ordinary roslaunch file: its args (``rtf``, ``rviz``, ``sim``,
``planners`` ...; per robot ``goal_<name>``, ``seed_<name>``, ``algorithm_<name>``, ``sigma_<name>``,
``iterations_<name>``, ``x_<name>``, ``y_<name>``, ``yaw_<name>``) only override the file. Each
planner gets its planner parameters as one YAML dict (``~planner``, built by
``PlannerParams.from_dict`` in the node) and the fleet's robot names by priority in ``/fleet/robots``.
"""
from __future__ import annotations

import copy
import difflib
import hashlib
import math
import os
import re
from dataclasses import dataclass, field
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple
from xml.sax.saxutils import escape, quoteattr

import yaml

from .params import ParamError, PlannerParams
from .yamlfile import read_mapping

FLEET_KEYS = ("world", "obstacles", "map", "defaults", "robots")
ROBOT_KEYS = ("name", "spawn", "goal", "colour", "priority", "algorithm", "obstacles", "planner")
NAME_RE = re.compile(r"^[A-Za-z][A-Za-z0-9_]*$")
PALETTE = ((1.0, 0.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.45, 1.0), (1.0, 0.55, 0.0), (0.6, 0.0, 0.8),
           (0.0, 0.6, 0.3), (0.55, 0.35, 0.1), (1.0, 0.0, 0.6))


class FleetError(ParamError):
    """A fleet file that cannot be used; the message names the file, the robot and the key."""


@dataclass(frozen=True)
class RobotSpec:
    name: str
    spawn: Tuple[float, float, float]           # x, y, yaw in map
    goal: Optional[Tuple[float, float]]         # None: waits for a goal (rviz, move_base)
    colour: Tuple[float, float, float]
    priority: int                               # lower first
    obstacles: str
    planner: Dict[str, Any]                     # PlannerParams.from_dict input (algorithm included)


@dataclass(frozen=True)
class Fleet:
    robots: Tuple[RobotSpec, ...]
    world: str = ""          # SDF path ("" = the package's worlds/mundo.world)
    obstacles: str = "prueba1"
    map: str = ""            # map_server YAML ("" = the package's maps/mapa.yaml)
    source: str = ""

    @property
    def names(self) -> List[str]:
        """Robot names by priority (then by their order in the file)."""
        return [r.name for r in sorted(self.robots, key=lambda r: r.priority)]


def _unknown(data: Mapping, known: Sequence[str], where: str) -> None:
    for key in data:
        if key not in known:
            near = difflib.get_close_matches(str(key), known, n=1)
            hint = f"; did you mean '{near[0]}'?" if near else f"; known: {', '.join(known)}"
            raise FleetError(f"{where}: unknown key '{key}'{hint}")


def _numbers(value, n: int, where: str) -> Tuple[float, ...]:
    if isinstance(value, str):
        value = value.replace(",", " ").split()
    try:
        out = tuple(float(v) for v in value)
    except (TypeError, ValueError):
        raise FleetError(f"{where}={value!r} must be {n} numbers") from None
    if len(out) != n or not all(math.isfinite(v) for v in out):
        raise FleetError(f"{where}={value!r} must be {n} finite numbers")
    return out


def _merge(base: Mapping, over: Mapping) -> dict:
    out = copy.deepcopy(dict(base))
    for k, v in over.items():
        out[k] = _merge(out[k], v) if isinstance(v, Mapping) and isinstance(out.get(k), Mapping) else copy.deepcopy(v)
    return out


def parse_fleet(data: Mapping, source: str = "fleet") -> Fleet:
    """A validated :class:`Fleet` from a mapping (a fleet file's contents)."""
    _unknown(data, FLEET_KEYS, source)
    defaults = data.get("defaults") or {}
    if not isinstance(defaults, Mapping):
        raise FleetError(f"{source}: defaults must be a mapping of robot keys")
    _unknown(defaults, [k for k in ROBOT_KEYS if k not in ("name", "spawn", "goal", "priority")], f"{source}: defaults")
    items = data.get("robots")
    if not isinstance(items, list) or not items:
        raise FleetError(f"{source}: robots must be a non-empty list")
    robots, seen = [], set()
    for i, item in enumerate(items):
        if not isinstance(item, Mapping):
            raise FleetError(f"{source}: robots[{i}] must be a mapping")
        where = f"{source}: robot {item.get('name', i)!s}"
        _unknown(item, ROBOT_KEYS, where)
        r = _merge(defaults, item)
        name = str(r.get("name", ""))
        if not NAME_RE.match(name):
            raise FleetError(f"{where}: name {name!r} must be a ROS name (a letter, then letters, digits, _)")
        if name in seen:
            raise FleetError(f"{where}: the name {name} is used twice")
        seen.add(name)
        if "spawn" not in r:
            raise FleetError(f"{where}: spawn [x, y, yaw] is required")
        spawn = _numbers(r["spawn"], 3, f"{where}: spawn")
        goal = None if r.get("goal") in (None, "", []) else _numbers(r["goal"], 2, f"{where}: goal")
        colour = _numbers(r.get("colour", PALETTE[i % len(PALETTE)]), 3, f"{where}: colour")
        if not all(0.0 <= c <= 1.0 for c in colour):
            raise FleetError(f"{where}: colour {list(colour)} must be r, g, b in [0, 1]")
        priority = r.get("priority", i)
        if isinstance(priority, bool) or not isinstance(priority, int):
            raise FleetError(f"{where}: priority={priority!r} must be an integer (lower goes first)")
        planner = dict(r.get("planner") or {})
        if "algorithm" in r:
            planner["algorithm"] = r["algorithm"]
        try:
            PlannerParams.from_dict(planner)
        except ParamError as exc:
            raise FleetError(f"{where}: planner: {exc}") from None
        robots.append(RobotSpec(name, spawn, goal, colour, priority, str(r.get("obstacles", data.get("obstacles", "prueba1"))),
                                planner))
    prios = [r.priority for r in robots]
    if len(set(prios)) != len(prios):
        raise FleetError(f"{source}: two robots share a priority ({sorted(prios)}): priorities must differ")
    return Fleet(tuple(robots), world=str(data.get("world", "") or ""), obstacles=str(data.get("obstacles", "prueba1")),
                 map=str(data.get("map", "") or ""), source=source)


def load_fleet(path: str) -> Fleet:
    """The fleet file at ``path``; relative ``world``/``map`` paths are taken from the file's folder."""
    data = read_mapping(path, FleetError, "fleet file")
    fleet = parse_fleet(data, source=path)
    here = os.path.dirname(os.path.abspath(path))

    def resolve(p: str) -> str:
        return p if not p or os.path.isabs(p) or p.startswith("$(") else os.path.normpath(os.path.join(here, p))

    return Fleet(fleet.robots, world=resolve(fleet.world), obstacles=fleet.obstacles, map=resolve(fleet.map), source=path)


# -- launch file ----------------------------------------------------------------------------------------
def _flow(value) -> str:
    return yaml.safe_dump(value, default_flow_style=True, width=10 ** 6).strip()


MUNDO_MAP = "$(eval find('path_planning') + '/maps/mapa.yaml' if arg('world').endswith('/mundo.world') else '')"
# Per-robot overrides: <key>_<robot>; empty means the fleet-wide arg of the same key, else the fleet file.
ROBOT_ARGS = (("x", "spawn x, m"), ("y", "spawn y, m"), ("yaw", "spawn heading, rad"),
              ("goal", "goal 'X Y'; none: wait for a goal (rviz, move_base)"), ("algorithm", "algorithm"),
              ("seed", "planner seed"), ("sigma", "RRT step, m"), ("iterations", "sample budget"),
              ("early_stop", "PRM stopping rule near the goal"), ("obstacles", "virtual obstacle set"),
              ("map_source", "world | map | both"))


def launch_args(fleet: Fleet) -> List[Tuple[str, str, str]]:
    """(name, default, doc) of every arg of the fleet's generated launch file."""
    A = [("sim", "true", "start the simulator (false: use one that runs already; spawn poses are then not applied)"),
         ("rviz", "false", "open rviz with the fleet's config"),
         ("gui", "false", "open the pybullet window"),
         ("rtf", "1.0", "simulator real-time factor; 0 = as fast as possible, in lockstep with the planners"),
         ("lockstep", "true", "at rtf 0, the simulator waits for driven robots' commands (false: it outruns them)"),
         ("planners", " ".join(fleet.names), "the robots whose planner this launch starts (none; others: another host)"),
         ("visualize_growth", "$(arg rviz)", "replay the trees growing"),
         ("run_id", "", "label of the run in runs.csv"),
         ("results_dir", "", "where runs.csv goes; empty: the package's results/"),
         ("retries", "2", "replanning attempts with the next seed after 'no path'"),
         ("world", fleet.world or "$(find path_planning)/worlds/mundo.world", "Gazebo SDF world the planners plan in"),
         ("sim_world", "$(arg world)", "the simulator's world (another file: obstacles the planners do not know)"),
         ("map", fleet.map or MUNDO_MAP, "map served on /map; empty: the simulator's world rasterized"),
         ("serve_map", "true", "serve the map on /map and static_map"),
         ("map_tf", "true", "the simulator publishes map -> ROBOT/odom (false: a localizer or the mapper does)"),
         ("seed_sim", "0", "seed of the simulator's lidar and odometry noise"),
         ("odom_noise", "0.0", "std of the relative error of each wheel increment"),
         ("lidar_noise", "0.0", "std of the noise on each laser range, m"),
         ("gyro_bias", "", "the gyro's bias, rad/s (its sign drawn by seed_sim); empty: the TurtleBot3 Gazebo model's"),
         ("gyro_noise", "", "std of the gyro's white noise per sample, rad/s; empty: the TurtleBot3 Gazebo model's"),
         ("await_mapper", "", "true: at rtf 0 the simulator's first scans wait until a mapper listens to every "
                              "robot it maps (mapping.launch); empty: the simulator's default (they do not)"),
         ("await_controllers", "$(arg planners)", "at rtf 0 the simulator holds after its first odometry until these "
                                                  "robots' planners have sent their first command, so that all set off "
                                                  "at the same sim time (another host's too: name them); empty or none: no wait"),
         ("goals", "true", "false: every robot waits for a goal (rviz, move_base, an explorer), whatever the file says"),
         ("bounds", "", "planning bounds 'x_min x_max y_min y_max', m; empty: the world's"),
         ("algorithm", "", "every robot's algorithm; empty: the fleet file's"),
         ("seed", "", "base seed: the i-th robot of the file plans with seed + i; empty: the fleet file's"),
         ("obstacles", "", "every robot's virtual obstacle set; empty: the fleet file's"),
         ("map_source", "world", "what the planners plan on: world | map (/map) | both (map + virtual obstacles)"),
         ("allow_unknown", "false", "plans may cross unknown map cells"),
         ("extraction", "", "astar | thesis; empty: planner.yaml's"),
         ("smooth", "", "shortcut-smooth the paths (true | false); empty: planner.yaml's")]
    for r in fleet.robots:
        spawn = dict(zip(("x", "y", "yaw"), (f"{v:g}" for v in r.spawn)))
        goal = "none" if r.goal is None else f"{r.goal[0]:g} {r.goal[1]:g}"
        for key, doc in ROBOT_ARGS:
            default = spawn.get(key, goal if key == "goal" else "")
            A.append((f"{key}_{r.name}", default, f"{r.name}: {doc}" + ("" if key in spawn or key == "goal" else "; empty: the fleet-wide arg, else the fleet file's")))
    return A


def _arg(name: str, default, doc: str) -> str:
    return f'  <arg name="{name}" default={quoteattr(str(default))} doc={quoteattr(doc)}/>'


def _either(n: str, key: str, fallback: str = "") -> str:
    """The eval of robot ``n``'s value of ``key``: its own arg, else the fleet-wide one, else ``fallback``
    (``str``: roslaunch's eval types its args, and 0 or false must not fall through)."""
    return f"$(eval str(arg('{key}_{n}')) or str(arg('{key}'))" + (f" or {fallback!r})" if fallback else ")")


IN_LOCKSTEP = "float(arg('rtf')) == 0 and arg('lockstep')"   # roslaunch eval: the simulator runs in lockstep


def launch_xml(fleet: Fleet, rviz_config: str = "") -> str:
    """The roslaunch file of the whole fleet: simulator, one state publisher and planner per robot,
    map server, optional rviz (``rviz_config``)."""
    L = ["<launch>",
         f"  <!-- Generated by path_planning.fleet from {escape(fleet.source)}: edit that file, not this one. -->"]
    L += [_arg(*a) for a in launch_args(fleet)]
    L += ['  <param name="/use_sim_time" value="true"/>',
          f'  <rosparam param="/fleet/robots">{_flow(fleet.names)}</rosparam>',
          '  <group if="$(arg sim)">',
          '    <group if="$(arg serve_map)">',
          '''      <node if="$(eval arg('map') != '')" pkg="path_planning" type="map_server" name="map_server" args="$(arg map)"/>''',
          '''      <node if="$(eval arg('map') == '')" pkg="path_planning" type="map_server" name="map_server" args="--world $(arg sim_world)"/>''',
          '    </group>',
          '    <node pkg="path_planning" type="sim_node" name="sim" output="screen" required="true">',
          '      <param name="world" value="$(arg sim_world)"/>',
          '      <param name="urdf" value="$(find path_planning)/urdf/turtlebot3_burger.urdf"/>',
          '      <param name="gui" value="$(arg gui)"/>',
          '      <param name="rtf" value="$(arg rtf)"/>',
          '''      <param unless="$(arg lockstep)" name="lockstep_lag" value="0.0"/>''',
          '      <param name="seed" value="$(arg seed_sim)"/>',
          '      <param name="odom_noise" value="$(arg odom_noise)"/>',
          '      <param name="lidar_noise" value="$(arg lidar_noise)"/>',
          '''      <param if="$(eval arg('gyro_bias') != '')" name="gyro_bias" value="$(arg gyro_bias)"/>''',
          '''      <param if="$(eval arg('gyro_noise') != '')" name="gyro_noise" value="$(arg gyro_noise)"/>''',
          # the start waits only in lockstep (the simulator warns of one set where it cannot apply)
          f'''      <param if="$(eval arg('await_mapper') != '' and {IN_LOCKSTEP})" '''
          '''name="await_mapper" value="$(arg await_mapper)"/>''',
          '''      <param name="await_controllers" value="$(eval ' '.join([n for n in arg('await_controllers').split() '''
          f'''if n != 'none']) if {IN_LOCKSTEP} else '')"/>''',
          '      <param name="publish_map_tf" value="$(arg map_tf)"/>',
          '      <rosparam subst_value="true">',
          '        robots:']
    for r in fleet.robots:
        n = r.name
        L.append(f"          - {{name: {n}, x: $(arg x_{n}), y: $(arg y_{n}), yaw: $(arg yaw_{n})}}")
    L += ['      </rosparam>', '    </node>']
    for r in fleet.robots:
        L += [f'    <include file="$(find path_planning)/launch/includes/robot.launch.xml">',
              f'      <arg name="robot" value="{r.name}"/>', '    </include>']
    L.append('  </group>')
    for r in fleet.robots:      # rviz's RobotModels when the simulator (and its descriptions) run elsewhere
        L.append(f'  <param unless="$(arg sim)" name="/{r.name}/robot_description" '
                 'textfile="$(find path_planning)/urdf/turtlebot3_burger.urdf"/>')
    for i, r in enumerate(fleet.robots):
        n = r.name
        L += [f'''  <group ns="{n}" if="$(eval '{n}' in arg('planners').split())">''',
              '    <node pkg="path_planning" type="planner_node" name="planner" output="screen">',
              f'      <param name="robot" value="{n}"/>',
              f'      <param name="priority" value="{r.priority}"/>',
              f'''      <param name="goal" value="$(eval arg('goal_{n}') if str(arg('goals')).lower() == 'true' else 'none')"/>''',
              f'      <param name="obstacles" value="{_either(n, "obstacles", r.obstacles)}"/>',
              '      <param name="world" value="$(arg world)"/>',
              '      <param name="bounds" value="$(arg bounds)"/>',
              f'      <param name="map_source" value="{_either(n, "map_source")}"/>',
              '      <param name="allow_unknown" value="$(arg allow_unknown)"/>',
              '      <param name="visualize_growth" value="$(arg visualize_growth)"/>',
              '      <param name="retries" value="$(arg retries)"/>',
              '      <param name="run_id" value="$(arg run_id)"/>',
              '      <param name="results_dir" value="$(arg results_dir)"/>',
              f'      <rosparam param="planner">{escape(_flow(r.planner))}</rosparam>',
              f'      <rosparam param="colour">{_flow([float(c) for c in r.colour])}</rosparam>',
              '      <rosparam param="controller" command="load" file="$(find path_planning)/params/controller.yaml"/>']
        overrides = {"algorithm": _either(n, "algorithm"),
                     "seed": f"$(eval str(arg('seed_{n}')) or (str(int(arg('seed')) + {i}) if str(arg('seed')) else ''))",
                     "sigma": f"$(arg sigma_{n})", "iterations": f"$(arg iterations_{n})",
                     "early_stop": f"$(arg early_stop_{n})", "extraction": "$(arg extraction)", "smooth": "$(arg smooth)"}
        for key, value in overrides.items():
            test = value[len("$(eval "):-1] if value.startswith("$(eval ") else f"arg('{value[6:-1]}')"
            L.append(f'''      <param if="$(eval ({test}) != '')" name="{key}" value="{value}"/>''')
        L += ['    </node>', '  </group>']
    if rviz_config:
        L.append(f'  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d {escape(rviz_config)}"/>')
    L.append("</launch>")
    return "\n".join(L) + "\n"


def check_overrides(fleet: Fleet, overrides: Sequence[str]) -> None:
    """Refuse an ``ARG:=VALUE`` the generated launch file does not declare (roslaunch would drop it
    silently), with a did-you-mean."""
    known = [a[0] for a in launch_args(fleet)]
    for item in overrides:
        name = item.split(":=", 1)[0]
        if name not in known:
            old = re.match(r"^([A-Za-z][A-Za-z0-9_]*?)_(x|y|yaw)$", name)    # the earlier r1_x spelling
            near = [f"{old.group(2)}_{old.group(1)}"] if old and old.group(1) in fleet.names else \
                difflib.get_close_matches(name, known, n=1)
            hint = f"; did you mean '{near[0]}'?" if near else f"; the fleet's robots: {', '.join(fleet.names)}"
            raise FleetError(f"{fleet.source}: unknown launch arg '{name}'{hint}")


# -- rviz config ----------------------------------------------------------------------------------------
def rviz_config(fleet: Fleet, template: str) -> str:
    """The package's rviz config (``template``) with its first robot's displays and tools repeated for
    every robot of the fleet, in the robot's colour."""
    with open(template) as f:
        cfg = yaml.safe_load(f)
    vm = cfg["Visualization Manager"]
    first = _first_robot(vm)
    common = [d for d in vm["Displays"] if not str(d.get("Name", "")).split(" ")[0] in _robot_names(vm)]
    per = [d for d in vm["Displays"] if str(d.get("Name", "")).startswith(first + " ")]
    tools_common = [t for t in vm["Tools"] if not _robot_topic(t)]
    tools_per = [t for t in vm["Tools"] if _robot_topic(t) == first]
    displays, tools = list(common), []
    for r in fleet.robots:
        rgb = "; ".join(str(int(round(255 * c))) for c in r.colour)
        for d in per:
            d2 = _rename(d, first, r.name)
            if d2.get("Class") in ("rviz/Path", "rviz/LaserScan"):
                d2["Color"] = rgb
            displays.append(d2)
        tools += [_rename(t, first, r.name) for t in tools_per]
    vm["Displays"] = displays
    vm["Tools"] = [t for t in tools_common if t.get("Class") != "rviz/PublishPoint"] + tools + \
                  [t for t in tools_common if t.get("Class") == "rviz/PublishPoint"]
    cfg["Panels"][1]["Expanded"] = [f"/2D Nav Goal{i + 1}" for i in range(len(fleet.robots))]
    return yaml.safe_dump(cfg, sort_keys=False)


def _robot_topic(tool: Mapping) -> str:
    m = re.match(r"^/([A-Za-z][A-Za-z0-9_]*)/(move_base_simple/goal|initialpose)$", str(tool.get("Topic", "")))
    return m.group(1) if m else ""


def _robot_names(vm: Mapping) -> set:
    return {_robot_topic(t) for t in vm["Tools"]} - {""}


def _first_robot(vm: Mapping) -> str:
    names = [_robot_topic(t) for t in vm["Tools"] if _robot_topic(t)]
    if not names:
        raise FleetError("the rviz template has no per-robot 2D Nav Goal tool to repeat")
    return names[0]


def _rename(obj, old: str, new: str):
    if isinstance(obj, dict):
        return {k: _rename(v, old, new) for k, v in obj.items()}
    if isinstance(obj, list):
        return [_rename(v, old, new) for v in obj]
    if isinstance(obj, str):
        return re.sub(rf"(?<![A-Za-z0-9_]){re.escape(old)}(?![A-Za-z0-9_])", new, obj)
    return obj


def write(fleet: Fleet, out_dir: str, template: str) -> Tuple[str, str]:
    """Write ``<stem>-<hash>.launch`` and ``.rviz`` for ``fleet`` into ``out_dir``; returns their paths."""
    os.makedirs(out_dir, exist_ok=True)
    stem = os.path.splitext(os.path.basename(fleet.source))[0] or "fleet"
    rviz_text = rviz_config(fleet, template)
    digest = hashlib.sha1((repr(fleet) + rviz_text).encode()).hexdigest()[:8]
    rviz_path = os.path.join(out_dir, f"{stem}-{digest}.rviz")
    launch_path = os.path.join(out_dir, f"{stem}-{digest}.launch")
    for path, text in ((rviz_path, rviz_text), (launch_path, launch_xml(fleet, rviz_path))):
        tmp = f"{path}.{os.getpid()}.part"
        with open(tmp, "w") as f:
            f.write(text)
        os.replace(tmp, path)
    return launch_path, rviz_path


# -- command line ---------------------------------------------------------------------------------------
USAGE = """usage: fleet FLEET.yaml [ARG:=VALUE ...] [--launch WRAPPER] [--print | --write | --dump-params]

Writes the launch file and rviz config of the fleet in FLEET.yaml into $ROS_HOME/fleet/ and runs
roslaunch on it with the ARG:=VALUE overrides (rtf:=0 rviz:=true planners:="r1" goal_r1:="1 2" ...);
an ARG the generated file does not declare is an error. --print prints the launch file, --write only
writes both files and prints their paths, --dump-params prints the parameters the run would set. Started as a node from a launch file (bringup.launch) it
runs the fleet under that launch's master and stops it with that launch; --launch WRAPPER (that
launch file) also takes the ARG:=VALUE given to roslaunch for WRAPPER on its command line that
WRAPPER does not declare (goal_r3:=none), which roslaunch itself would drop without a word."""

ROSLAUNCH_VALUE_OPTIONS = {"-p", "--port", "-u", "--uuid", "--run_id", "--pid", "--args", "--find-node", "-c",
                           "--child", "--server_uri", "--sigint-timeout", "--sigterm-timeout", "--master-logger-level"}


def command_line_overrides(wrapper: str, argv: Sequence[str], package: str = "path_planning") -> List[str]:
    """The ``ARG:=VALUE`` of a roslaunch command line ``argv`` (its process's argv) that run ``wrapper``
    as a top-level file and that ``wrapper`` does not declare; [] when ``argv`` does not run it."""
    import xml.etree.ElementTree as ET

    start = next((i for i, a in enumerate(argv) if os.path.basename(a) == "roslaunch"), None)
    if start is None:
        return []
    args, files, skip = list(argv[start + 1:]), [], False
    for a in args:
        if skip or ":=" in a:
            skip = False
            continue
        if a.startswith("-"):
            skip = a in ROSLAUNCH_VALUE_OPTIONS
        else:
            files.append(a)
    if files and not files[0].endswith((".launch", ".xml", ".test")):
        files = [f for f in files[1:]] if files[0] == package else []
    mine = os.path.basename(wrapper)
    if not any(os.path.basename(f) == mine and (os.sep not in f or os.path.realpath(f) == os.path.realpath(wrapper))
               for f in files):
        return []
    declared = {a.get("name") for a in ET.parse(wrapper).getroot().findall("arg")}
    return [a for a in args if ":=" in a and not a.startswith("_") and a.split(":=", 1)[0] not in declared]


def _parent_argv() -> List[str]:
    try:
        with open(f"/proc/{os.getppid()}/cmdline", "rb") as f:
            return [a.decode(errors="replace") for a in f.read().split(b"\0") if a]
    except OSError:
        return []


def normalize_overrides(overrides: Sequence[str]) -> List[str]:
    """``goal_X:=`` (empty, which roslaunch drops) means no goal: ``goal_X:=none``; other empty values
    mean the default and are left out."""
    out = []
    for item in overrides:
        name, value = item.split(":=", 1)
        if value.strip() == "":
            if name.startswith("goal_"):
                out.append(f"{name}:=none")
            continue
        out.append(item)
    return out


def main(argv: Optional[Sequence[str]] = None) -> int:
    import signal
    import subprocess
    import sys

    from .world import package_root

    argv = list(sys.argv[1:] if argv is None else argv)
    as_node = any(a.startswith("__name:=") for a in argv)
    argv = [a for a in argv if not a.startswith("__")]          # roslaunch's remapping args
    wrapper = ""
    if "--launch" in argv:
        i = argv.index("--launch")
        wrapper = argv[i + 1] if i + 1 < len(argv) else ""
        del argv[i:i + 2]
    files = [a for a in argv if ":=" not in a and not a.startswith("-")]
    flags = [a for a in argv if a.startswith("-")]
    overrides = [a for a in argv if ":=" in a]
    if len(files) != 1 or set(flags) - {"--print", "--write", "--dump-params"} or "-h" in flags or "--help" in flags:
        print(USAGE, file=sys.stderr)
        return 2
    try:
        if wrapper:
            overrides += command_line_overrides(wrapper, _parent_argv())
        overrides = normalize_overrides(overrides)
        fleet = load_fleet(files[0])
        check_overrides(fleet, overrides)
        template = os.path.join(package_root(), "rviz", "path_planning.rviz")
        out_dir = os.path.join(os.environ.get("ROS_HOME") or os.path.expanduser("~/.ros"), "fleet")
        if "--print" in flags:
            print(launch_xml(fleet, os.path.join(out_dir, "fleet.rviz")), end="")
            return 0
        launch, rviz = write(fleet, out_dir, template)
    except (FleetError, OSError) as exc:
        print(f"fleet: {exc}", file=sys.stderr)
        return 2
    if "--write" in flags:
        print(launch)
        print(rviz)
        return 0
    cmd = ["roslaunch"] + (["--dump-params"] if "--dump-params" in flags else []) + [launch] + overrides
    if not as_node or "--dump-params" in flags:
        os.execvp(cmd[0], cmd)
    child = subprocess.Popen(cmd)

    def stop(signum, _frame):
        child.send_signal(signal.SIGINT)

    signal.signal(signal.SIGINT, stop)
    signal.signal(signal.SIGTERM, stop)
    return child.wait()
