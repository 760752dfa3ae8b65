#!/usr/bin/env bash
# Fails if a module includes or links what it must not see (docs/architecture.md, "Dependency direction").
# Every pair of modules is decided by the table below: a module may use only the modules it lists; any other
# nanoteleop module, in an #include or in a nanoteleop::<module> link of its CMakeLists.txt, is a violation.
# Usage: check_dependency_rules.sh <source-root>
set -euo pipefail
root=${1:?usage: check_dependency_rules.sh <source-root>}
cd "$root"

modules=(common nanophysics contact actuators scaling teleop devices teleop_dds simulation session identification config
         assembly runner distributed calibration live liveview apps)

# module -> the modules it may use (besides itself).
declare -A allowed=(
  [common]=""
  [nanophysics]="common"
  [contact]="nanophysics common"
  [actuators]="common"
  [scaling]="common"
  [teleop]="scaling common"
  [devices]="teleop scaling common"
  [teleop_dds]="session teleop scaling common"
  [simulation]="contact actuators nanophysics common"
  [session]="teleop simulation contact actuators nanophysics scaling common"
  [identification]="simulation contact nanophysics actuators common"
  [config]="common"
  [assembly]="config session simulation teleop devices contact actuators nanophysics scaling common"
  [runner]="assembly config session simulation teleop contact actuators nanophysics scaling common"
  [distributed]="runner teleop_dds assembly config session simulation teleop contact actuators nanophysics scaling common"
  [calibration]="runner identification assembly config simulation contact actuators nanophysics common"
  [live]="distributed runner teleop_dds assembly config session simulation teleop contact actuators nanophysics scaling common"
  [liveview]="live runner assembly config session teleop scaling common"
  [apps]="liveview live devices calibration distributed runner teleop_dds assembly config identification session simulation teleop contact actuators nanophysics scaling common"
)

sundials='(cvode|cvodes|arkode|ida|idas|kinsol|sundials|nvector|sunmatrix|sunlinsol|sunnonlinsol)/'
# module -> the heavy third-party headers it may include (extended regex alternatives inside <...>).
declare -A third_party=(
  [simulation]="${sundials}"
  [identification]="ceres/|zip\.h|nlohmann/"
  [config]="yaml-cpp/"
  [runner]="nlohmann/|yaml-cpp/"
  [calibration]="ceres/|nlohmann/"
  [apps]="CLI/|nlohmann/"
  [teleop_dds]="dds/"
  [liveview]="civetweb\.h|nlohmann/"
)
heavy="ceres/|dds/|yaml-cpp/|nlohmann/|CLI/|zip\.h|civetweb\.h|${sundials}"

status=0
violation() {
  echo "dependency rule violated $*" >&2
  status=1
}

for module in "${modules[@]}"; do
  [[ -d $module ]] || continue
  forbidden=()
  for other in "${modules[@]}"; do
    [[ $other == "$module" ]] && continue
    [[ " ${allowed[$module]} " == *" $other "* ]] && continue
    forbidden+=("$other")
  done
  if ((${#forbidden[@]} > 0)); then
    alternatives=$(IFS='|'; echo "${forbidden[*]}")
    while IFS= read -r hit; do
      violation "in ${module}/ (may use: ${allowed[$module]:-nothing}): ${hit}"
    done < <(grep -rEn --include='*.h' --include='*.hpp' --include='*.cc' --include='*.cpp' \
               "^[[:space:]]*#[[:space:]]*include[[:space:]]*\"(${alternatives})/" "$module" || true)
    while IFS= read -r hit; do
      violation "in ${module}/ links (may use: ${allowed[$module]:-nothing}): ${hit}"
    done < <(grep -rEn --include='CMakeLists.txt' --include='*.cmake' \
               "nanoteleop(::|_)(${alternatives})\b" "$module" | grep -Ev 'nanoteleop_add_(library|test)\(' || true)
  fi
  # Heavy third-party headers: only where listed.
  own=${third_party[$module]:-}
  while IFS= read -r hit; do
    header=$(sed -E 's/.*<([^>]*)>.*/\1/' <<<"${hit#*:*:}")
    if [[ -n $own ]] && grep -Eq "^(${own})" <<<"$header"; then continue; fi
    violation "in ${module}/ (third-party header outside its module): ${hit}"
  done < <(grep -rEn --include='*.h' --include='*.hpp' --include='*.cc' --include='*.cpp' \
             "^[[:space:]]*#[[:space:]]*include[[:space:]]*<(${heavy})" "$module" || true)
done

# Tests and benchmarks of a module may use what the module may; apps/ headers and the CLI library belong to the
# program alone: only apps/ and tests/apps may include them or link nanoteleop::cli.
while IFS= read -r hit; do
  violation "(apps/ included outside apps/ and tests/apps/): ${hit}"
done < <(grep -rEn --include='*.h' --include='*.cc' '^[[:space:]]*#[[:space:]]*include[[:space:]]*"apps/' . \
           | grep -Ev '^\./(apps|tests/apps|tests/architecture|build[^/]*)/' || true)
while IFS= read -r hit; do
  violation "(the CLI library linked outside apps/ and tests/apps/): ${hit}"
done < <(grep -rEn --include='CMakeLists.txt' 'nanoteleop(::|_)cli\b' . \
           | grep -Ev '^\./(apps|tests/apps|tests/architecture|build[^/]*)/' || true)

# Only simulation/ may include SUNDIALS and only teleop_dds/ Cyclone DDS, anywhere in the tree (tests included).
while IFS= read -r hit; do
  violation "(SUNDIALS outside simulation/): ${hit}"
done < <(grep -rEn --include='*.h' --include='*.cc' "^[[:space:]]*#[[:space:]]*include[[:space:]]*<${sundials}" . \
           | grep -Ev '^\./(simulation|tests/simulation|build[^/]*)/' || true)
while IFS= read -r hit; do
  violation "(Cyclone DDS outside teleop_dds/): ${hit}"
done < <(grep -rEn --include='*.h' --include='*.cc' '^[[:space:]]*#[[:space:]]*include[[:space:]]*<dds/' . \
           | grep -Ev '^\./(teleop_dds|tests/teleop_dds|build[^/]*)/' || true)

if ((status == 0)); then echo "dependency rules hold"; fi
exit $status
