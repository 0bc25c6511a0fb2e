#!/usr/bin/env bash
# menuTesis.sh — the thesis's test menu (Annex VI, Figures VI.5-VI.9), over the path_planning package.
#
# Interactive:   ./menuTesis.sh [--rviz]
# Scripted:      ./menuTesis.sh --prueba 2 --algoritmo prm [--obstaculos 4,1,7] [--seed 5]
#                  [--iteraciones N] [--iteraciones-r1 N] [--iteraciones-r2 N] [--sigma-r1 S] [--sigma-r2 S]
#                  [--meta-r1 X Y] [--meta-r2 X Y] [--trials N] [--plot] [--record] [--rviz] [--rtf R]
# Mapping:       ./menuTesis.sh --mapeo [--rviz]   (the thesis's ejecutar_gmapping: maps/mapa.pgm + .yaml)
#
# Each run starts what is not running (a ROS master at ROS_MASTER_URI, the simulator, one planner per
# robot, a monitor) through launch/prueba.launch, runs both robots in parallel, waits for both results
# and prints the table in the thesis's layout. Headless unless --rviz. Ctrl-C stops everything it
# started. Results: results/<run>.json, results/runs.csv, results/<run>.bag (--record), plots (--plot).
set -u

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
if [ -f "$ROOT/env.sh" ]; then          # in the source tree; installed, the caller's environment is used
  set +u
  if ! source "$ROOT/env.sh"; then exit 2; fi
  set -u
  PRUEBAS=("python3" "$ROOT/scripts/pruebas")
  RESULTS_DEFAULT="$ROOT/results"
else
  PRUEBAS=("rosrun" "path_planning" "pruebas")
  RESULTS_DEFAULT="${ROS_HOME:-$HOME/.ros}/path_planning/results"
fi
RESULTS="${PATH_PLANNING_RESULTS:-$RESULTS_DEFAULT}"
mkdir -p "$RESULTS"

PRUEBA="" ALG="" OBST="" SEED=1 ITER="" ITER_R1="" ITER_R2="" SIGMA_R1="" SIGMA_R2=""
META_R1="" META_R2="" TRIALS=1 PLOT=false RECORD=false RVIZ=false RTF=0 SCRIPTED=false MAPEO=false
LAUNCH_PID=""

usage() { sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'; }
die() { echo "menuTesis: $*" >&2; exit 2; }

while [ $# -gt 0 ]; do
  case "$1" in
    --prueba) PRUEBA=$2; SCRIPTED=true; shift 2 ;;
    --algoritmo) ALG=$2; shift 2 ;;
    --obstaculos) OBST=$2; shift 2 ;;
    --seed) SEED=$2; shift 2 ;;
    --iteraciones) ITER=$2; shift 2 ;;
    --iteraciones-r1) ITER_R1=$2; shift 2 ;;
    --iteraciones-r2) ITER_R2=$2; shift 2 ;;
    --sigma-r1) SIGMA_R1=$2; shift 2 ;;
    --sigma-r2) SIGMA_R2=$2; shift 2 ;;
    --meta-r1) META_R1="$2 $3"; shift 3 ;;
    --meta-r2) META_R2="$2 $3"; shift 3 ;;
    --trials) TRIALS=$2; shift 2 ;;
    --plot) PLOT=true; shift ;;
    --record) RECORD=true; shift ;;
    --rviz) RVIZ=true; shift ;;
    --rtf) RTF=$2; shift 2 ;;
    --mapeo) MAPEO=true; shift ;;
    -h|--help) usage; exit 0 ;;
    *) die "unknown option '$1' (see --help)" ;;
  esac
done
[[ "$TRIALS" =~ ^[1-9][0-9]*$ ]] || die "--trials '$TRIALS' must be a positive integer"
[[ "$SEED" =~ ^[0-9]+$ ]] || die "--seed '$SEED' must be a non-negative integer"
RANDOM=$SEED   # Prueba 2's draw repeats with the seed, like every other random choice

# --- stopping cleanly ----------------------------------------------------------------------------
stop_run() {
  if [ -n "$LAUNCH_PID" ] && kill -0 "$LAUNCH_PID" 2>/dev/null; then
    kill -INT "$LAUNCH_PID" 2>/dev/null
    for _ in $(seq 1 150); do kill -0 "$LAUNCH_PID" 2>/dev/null || break; sleep 0.1; done
    kill -TERM "$LAUNCH_PID" 2>/dev/null
    wait "$LAUNCH_PID" 2>/dev/null
  fi
  LAUNCH_PID=""
}
on_interrupt() {
  echo
  echo "Interrumpido: deteniendo la prueba..."
  stop_run
  exit 130
}
trap on_interrupt INT TERM

# --- one run --------------------------------------------------------------------------------------
# run_once PRUEBA ALG SEED -> prints the table; sets LAST_JSON
run_once() {
  local prueba=$1 alg=$2 seed=$3
  local args=(--prueba "$prueba" --algoritmo "$alg" --seed "$seed")
  [ -n "$OBST" ] && args+=(--obstaculos "$OBST")
  [ -n "$ITER" ] && args+=(--iteraciones "$ITER")
  [ -n "$ITER_R1" ] && args+=(--iteraciones-r1 "$ITER_R1")
  [ -n "$ITER_R2" ] && args+=(--iteraciones-r2 "$ITER_R2")
  [ -n "$SIGMA_R1" ] && args+=(--sigma-r1 "$SIGMA_R1")
  [ -n "$SIGMA_R2" ] && args+=(--sigma-r2 "$SIGMA_R2")
  # shellcheck disable=SC2206
  [ -n "$META_R1" ] && args+=(--meta-r1 $META_R1)
  # shellcheck disable=SC2206
  [ -n "$META_R2" ] && args+=(--meta-r2 $META_R2)
  local launch_args
  launch_args=$("${PRUEBAS[@]}" launch-args "${args[@]}") || return 2
  local run_id
  run_id="prueba${prueba}-${alg}-$(date +%Y%m%d-%H%M%S)-s${seed}"
  LAST_JSON="$RESULTS/$run_id.json"
  LAST_BAG="$RESULTS/$run_id.bag"
  local port=${ROS_MASTER_URI##*:}; port=${port%%/*}
  local log="$RESULTS/$run_id.log"
  mapfile -t la <<< "$launch_args"
  local sim=true rviz=$RVIZ
  if rosnode list 2>/dev/null | grep -qx /sim; then
    # A simulator is already running (and maybe Rviz): use it; put the robots at the test's starts,
    # as the thesis's user did with Rviz's 2D Pose Estimate.
    sim=false
    rosnode list 2>/dev/null | grep -qx /rviz && rviz=false
    local r x y
    for r in r1 r2; do
      x=$(printf '%s\n' "${la[@]}" | sed -n "s/^${r}_x:=//p"); y=$(printf '%s\n' "${la[@]}" | sed -n "s/^${r}_y:=//p")
      echo "Simulador en marcha: $r a la salida ($x, $y)"
      rostopic pub -1 "/$r/initialpose" geometry_msgs/PoseWithCovarianceStamped \
        "{header: {frame_id: map}, pose: {pose: {position: {x: $x, y: $y}, orientation: {w: 1.0}}}}" > /dev/null
    done
  fi
  echo "Ejecutando Prueba $prueba con ${alg^^} (semilla $seed)... registro: $log"
  roslaunch -p "$port" path_planning prueba.launch "${la[@]}" output:="$LAST_JSON" run_id:="$run_id" \
    results_dir:="$RESULTS" rviz:="$rviz" sim:="$sim" rtf:="$RTF" record:="$RECORD" bag:="$LAST_BAG" \
    > "$log" 2>&1 &
  LAUNCH_PID=$!
  wait "$LAUNCH_PID" 2>/dev/null
  LAUNCH_PID=""
  if [ ! -f "$LAST_JSON" ]; then
    echo "La prueba terminó sin resultados; últimas líneas de $log:" >&2
    tail -15 "$log" >&2
    return 1
  fi
  "${PRUEBAS[@]}" table "$LAST_JSON"
  grep -E "refused|no path|NO_PATH" "$log" | sed 's/^/  /' | head -4
  return 0
}

run_test() {
  local prueba=$1 alg=$2
  local files=()
  local k
  for k in $(seq 0 $((TRIALS - 1))); do
    [ "$TRIALS" -gt 1 ] && echo "--- Ensayo $((k + 1)) de $TRIALS"
    run_once "$prueba" "$alg" $((SEED + 10 * k)) || return $?
    files+=("$LAST_JSON")
  done
  if [ "$TRIALS" -gt 1 ] || [ "$PLOT" = true ]; then
    local sum=(summary "${files[@]}" --title "Prueba $prueba ${alg^^}")
    [ "$PLOT" = true ] && sum+=(--plot "$RESULTS/prueba${prueba}-${alg}-$(date +%Y%m%d-%H%M%S).png")
    if [ "$TRIALS" -gt 1 ]; then
      echo
      "${PRUEBAS[@]}" "${sum[@]}"
    else
      "${PRUEBAS[@]}" "${sum[@]}" | grep '^grafico:'
    fi
  fi
  echo "CSV: $RESULTS/runs.csv"
  [ "$RECORD" = true ] && echo "Bag: $LAST_BAG"
  return 0
}

# --- interactive menus (the thesis's texts) ------------------------------------------------------
ask_coord() {  # ask_coord PROMPT DEFAULT -> REPLY_VALUE
  local prompt=$1 def=$2 v
  while true; do
    read -r -p "$prompt [$def]: " v || exit 0
    v=${v:-$def}
    if [[ "$v" =~ ^-?[0-9]+([.][0-9]+)?$ ]] && python3 -c "import sys; sys.exit(0 if -6 <= float('$v') <= 6 else 1)"; then
      REPLY_VALUE=$v; return 0
    fi
    echo "Coordenada fuera del rango"
  done
}

ask_int() {  # ask_int PROMPT DEFAULT
  local prompt=$1 def=$2 v
  while true; do
    read -r -p "$prompt" v || exit 0
    v=${v:-$def}
    if [[ "$v" =~ ^[1-9][0-9]*$ ]]; then REPLY_VALUE=$v; return 0; fi
    echo "$v es una opción inválida"
  done
}

ask_sigma() {  # ask_sigma PROMPT DEFAULT
  local prompt=$1 def=$2 v
  while true; do
    read -r -p "$prompt" v || exit 0
    v=${v:-$def}
    if [[ "$v" =~ ^[0-9]*[.]?[0-9]+$ ]] && python3 -c "import sys; sys.exit(0 if 0.1 <= float('$v') <= 0.9 else 1)"; then
      REPLY_VALUE=$v; return 0
    fi
    echo "Valor fuera del rango [0.1 0.9]"
  done
}

default_goal() {  # default_goal PRUEBA ROBOT
  python3 - "$1" "$2" <<'PY'
import sys
from path_planning.experiments import load_pruebas
q = load_pruebas()["pruebas"][int(sys.argv[1])]["queries"][sys.argv[2]]["goal"]
print(q[0], q[1])
PY
}

algorithm_menu() {  # algorithm_menu PRUEBA
  local prueba=$1
  PS3="Seleccione un algoritmo: "
  local opt
  select opt in Algoritmo_RRT Algoritmo_PRM Atras; do
    case "$opt" in
      Algoritmo_RRT) CHOSEN=rrt; return 0 ;;
      Algoritmo_PRM) CHOSEN=prm; return 0 ;;
      Atras) return 1 ;;
      *) echo "$REPLY es una opción inválida" ;;
    esac
  done
  exit 0   # end of input
}

prueba_1() {
  echo
  echo "PRUEBA 1"
  echo "Esta prueba permite variar las coordenadas de Salida y Llegada de los robots con obstaculos fijos"
  algorithm_menu 1 || return 0
  local r n g
  for r in r1 r2; do
    n=${r#r}
    g=$(default_goal 1 "$r")
    ask_coord "Ingrese la coordenada X de la meta del Robot $n" "${g% *}"; local x=$REPLY_VALUE
    ask_coord "Ingrese la coordenada Y de la meta del Robot $n" "${g#* }"; local y=$REPLY_VALUE
    if [ "$r" = r1 ]; then META_R1="$x $y"; else META_R2="$x $y"; fi
  done
  run_test 1 "$CHOSEN"
  META_R1="" META_R2=""
}

prueba_2() {
  echo
  echo "PRUEBA 2"
  echo "Esta prueba varia las coordenadas de Salida y Llegada de los robots con obstaculos aleatorios"
  algorithm_menu 2 || return 0
  local d1=$((RANDOM % 7 + 1)) d2=$((RANDOM % 7 + 1)) d3=$((RANDOM % 7 + 1))
  echo "Los obstaculos arbitrarios son: el $d1, el $d2 y el $d3"
  OBST="$d1,$d2,$d3"
  run_test 2 "$CHOSEN"
  OBST=""
}

prueba_3() {
  echo
  echo "PRUEBA 3"
  echo "En esta prueba el usuario puede variar los parametros de los algoritmos en el entorno laberinto"
  algorithm_menu 3 || return 0
  if [ "$CHOSEN" = rrt ]; then
    ask_int "Ingrese el numero de iteraciones: " 1000; ITER=$REPLY_VALUE
    ask_sigma "Ingrese el factor sigma [0.1 0.9] para el Robot 1: " 0.9; SIGMA_R1=$REPLY_VALUE
    ask_sigma "Ingrese el factor sigma [0.1 0.9] para el Robot 2: " 0.9; SIGMA_R2=$REPLY_VALUE
  else
    ask_int "Ingrese el numero de iteraciones del Robot 1: " 100; ITER_R1=$REPLY_VALUE
    ask_int "Ingrese el numero de iteraciones del Robot 2: " 100; ITER_R2=$REPLY_VALUE
  fi
  run_test 3 "$CHOSEN"
  ITER="" ITER_R1="" ITER_R2="" SIGMA_R1="" SIGMA_R2=""
}

main_menu() {
  while true; do
    echo
    PS3="Seleccione una prueba: "
    local opt
    select opt in Prueba_1_Obstaculos_Fijos Prueba_2_Obstaculos_Aleatorios Prueba_3_Laberinto Salir; do
      case "$opt" in
        Prueba_1_Obstaculos_Fijos) prueba_1; break ;;
        Prueba_2_Obstaculos_Aleatorios) prueba_2; break ;;
        Prueba_3_Laberinto) prueba_3; break ;;
        Salir) echo "Saliendo"; exit 0 ;;
        *) echo "$REPLY es una opción inválida" ;;
      esac
    done || exit 0
    [ -z "${opt:-}" ] && exit 0
  done
}

run_mapping() {
  local port=${ROS_MASTER_URI##*:}; port=${port%%/*}
  local log="$RESULTS/mapeo-$(date +%Y%m%d-%H%M%S).log"
  echo "Mapeando el mundo con los laseres de ambos robots... registro: $log"
  roslaunch -p "$port" path_planning mapping.launch rviz:="$RVIZ" rtf:="${MAP_RTF:-0}" > "$log" 2>&1 &
  LAUNCH_PID=$!
  wait "$LAUNCH_PID" 2>/dev/null
  LAUNCH_PID=""
  grep -E "saved|routes done|mapped" "$log" | sed 's/^.*\]: //' | tail -3
  echo "Mapa: $(rospack find path_planning)/maps/mapa.pgm y mapa.yaml"
}

if [ "$MAPEO" = true ]; then
  run_mapping
  exit $?
fi
if [ "$SCRIPTED" = true ]; then
  [[ "$PRUEBA" =~ ^[123]$ ]] || die "--prueba '$PRUEBA' must be 1, 2 or 3"
  [ "$ALG" = rrt ] || [ "$ALG" = prm ] || die "--algoritmo '$ALG' must be rrt or prm"
  run_test "$PRUEBA" "$ALG"
  exit $?
fi
main_menu
