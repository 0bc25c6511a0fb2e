#!/usr/bin/env bash
# menuTesis.sh — the thesis's test menu (Annex VI, Figures VI.5-VI.9), over the path_planning package.
#
# Interactive:   ./menuTesis.sh [--rviz] [run flags below, applied to every run]
# Scripted:      ./menuTesis.sh --prueba 2 --algoritmo prm [--obstaculos 4,1,7] [--seed 5]
#                  [--iteraciones N] [--iteraciones-r1 N] [--iteraciones-r2 N] [--sigma-r1 S] [--sigma-r2 S]
#                  [--meta-r1 X Y] [--meta-r2 X Y] [--trials N] [--plot] [--record] [--rviz] [--rtf R]
# Mapping:       ./menuTesis.sh --mapeo [--rviz]   (the thesis's ejecutar_gmapping: maps/mapa.pgm + .yaml)
#
# The menus and prompts are here; running is the `pruebas run` command (scripts/pruebas), which
# starts what is not running (a ROS master, the simulator, one planner per robot, a monitor), waits
# for both results and prints the table in the thesis's layout. Headless unless --rviz; Ctrl-C stops
# everything it started. Results: results/<run>.json, runs.csv, <run>.bag (--record), plots (--plot).
# Every flag's value is checked before anything starts.
#
# Exit codes: 0 every robot found its path and arrived; 1 a robot found no path or did not arrive;
# 2 bad input (a flag without its value, a value out of range); 3 a goal was refused (start or goal
# inside a wall or out of bounds); 4 a run ended without a robot's result; 130 interrupted.
# The interactive menu exits 0 at Salir or end of input.
set -u

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
if [ -f "$ROOT/env.sh" ]; then          # in the source tree; installed, the caller's environment is used
  set +u
  if ! source "$ROOT/env.sh"; then exit 2; fi
  set -u
  PRUEBAS=(python3 "$ROOT/scripts/pruebas")
else
  PRUEBAS=(rosrun path_planning pruebas)
fi

usage() { awk 'NR > 1 && !/^#/ { exit } NR > 1 { sub(/^# ?/, ""); print }' "$0"; }
die() { echo "menuTesis: $*" >&2; exit 2; }

MODE=menu RVIZ=false
for a in "$@"; do
  case "$a" in
    -h|--help) usage; exit 0 ;;
    --prueba) MODE=run ;;
    --mapeo) [ "$MODE" = run ] || MODE=map ;;
    --rviz) RVIZ=true ;;
  esac
done

# --- scripted: one test, run by pruebas (which checks every flag) -----------------------------------
if [ "$MODE" = run ]; then
  exec "${PRUEBAS[@]}" run "$@"
fi

# --- mapping ---------------------------------------------------------------------------------------
if [ "$MODE" = map ]; then
  for a in "$@"; do
    case "$a" in --mapeo|--rviz) ;; *) die "--mapeo takes only --rviz (got '$a'; see --help)" ;; esac
  done
  RESULTS="${PATH_PLANNING_RESULTS:-$ROOT/results}"
  mkdir -p "$RESULTS"
  port=${ROS_MASTER_URI##*:}; port=${port%%/*}
  log="$RESULTS/mapeo-$(date +%Y%m%d-%H%M%S).log"
  map="$(rospack find path_planning)/maps/mapa.yaml"
  echo "Mapeando el mundo con los laseres de ambos robots... registro: $log"
  trap 'kill -INT "$pid" 2>/dev/null; wait "$pid"; echo; echo "Interrumpido"; exit 130' INT TERM
  roslaunch -p "$port" path_planning mapping.launch rviz:="$RVIZ" rtf:="${MAP_RTF:-0}" > "$log" 2>&1 &
  pid=$!
  wait "$pid"
  grep -E "saved|routes done|mapped" "$log" | sed 's/^.*\]: //' | tail -3
  if [ "$map" -nt "$log" ]; then echo "Mapa: ${map%.yaml}.pgm y mapa.yaml"; exit 0; fi
  echo "El mapa no se guardó; últimas líneas de $log:" >&2
  tail -15 "$log" >&2
  exit 1
fi

# --- interactive menus (the thesis's texts) ---------------------------------------------------------
# Ranges and defaults come from pruebas (params/pruebas.yaml), which also checks the flags given here.
CONFIG=$("${PRUEBAS[@]}" menu-config "$@") || exit $?
eval "$CONFIG"
RUN_FLAGS=("$@")
DRAWS=0
trap 'echo; exit 130' INT TERM

in_range() {  # in_range VALUE LO HI: VALUE a decimal number within [LO, HI]
  [[ "$1" =~ ^-?[0-9]*[.]?[0-9]+$ ]] && awk -v v="$1" -v lo="$2" -v hi="$3" 'BEGIN { exit !(v + 0 >= lo + 0 && v + 0 <= hi + 0) }'
}

ask_coord() {  # ask_coord PROMPT DEFAULT -> REPLY_VALUE
  local prompt=$1 def=$2 v
  while true; do
    read -r -p "$prompt [$def]: " v || exit 0
    v=${v:-$def}
    if in_range "$v" "$COORD_MIN" "$COORD_MAX"; then REPLY_VALUE=$v; return 0; fi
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
    if in_range "$v" "$SIGMA_MIN" "$SIGMA_MAX"; then REPLY_VALUE=$v; return 0; fi
    echo "Valor fuera del rango [$SIGMA_MIN $SIGMA_MAX]"
  done
}

run() {  # run PRUEBA ALG [flags]: one test through pruebas; the menu goes on whatever its outcome
  "${PRUEBAS[@]}" run --prueba "$1" --algoritmo "$2" "${@:3}" "${RUN_FLAGS[@]}"
}

algorithm_menu() {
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
  algorithm_menu || return 0
  local goals=() r n g x y
  for r in r1 r2; do
    n=${r#r}
    g=GOAL_${r^^}; g=${!g}
    ask_coord "Ingrese la coordenada X de la meta del Robot $n" "${g% *}"; x=$REPLY_VALUE
    ask_coord "Ingrese la coordenada Y de la meta del Robot $n" "${g#* }"; y=$REPLY_VALUE
    goals+=("--meta-$r" "$x" "$y")
  done
  run 1 "$CHOSEN" "${goals[@]}"
}

prueba_2() {
  echo
  echo "PRUEBA 2"
  echo "Esta prueba varia las coordenadas de Salida y Llegada de los robots con obstaculos aleatorios"
  algorithm_menu || return 0
  run 2 "$CHOSEN" --sorteo "$DRAWS"   # pruebas draws the three obstacles and says which
  DRAWS=$((DRAWS + 1))
}

prueba_3() {
  echo
  echo "PRUEBA 3"
  echo "En esta prueba el usuario puede variar los parametros de los algoritmos en el entorno laberinto"
  algorithm_menu || return 0
  if [ "$CHOSEN" = rrt ]; then
    ask_int "Ingrese el numero de iteraciones: " "$P3_RRT_ITERATIONS"; local n=$REPLY_VALUE
    ask_sigma "Ingrese el factor sigma [$SIGMA_MIN $SIGMA_MAX] para el Robot 1: " "$P3_RRT_SIGMA"; local s1=$REPLY_VALUE
    ask_sigma "Ingrese el factor sigma [$SIGMA_MIN $SIGMA_MAX] para el Robot 2: " "$P3_RRT_SIGMA"; local s2=$REPLY_VALUE
    run 3 rrt --iteraciones "$n" --sigma-r1 "$s1" --sigma-r2 "$s2"
  else
    ask_int "Ingrese el numero de iteraciones del Robot 1: " "$P3_PRM_ITERATIONS"; local n1=$REPLY_VALUE
    ask_int "Ingrese el numero de iteraciones del Robot 2: " "$P3_PRM_ITERATIONS"; local n2=$REPLY_VALUE
    run 3 prm --iteraciones-r1 "$n1" --iteraciones-r2 "$n2"
  fi
}

while true; do
  echo
  PS3="Seleccione una prueba: "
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
