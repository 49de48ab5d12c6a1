# bash completion for `harc`: commands and subcommands, and the topics, services and nodes of
# the live graph (asked of the running system with a short discovery wait:
# $HARC_COMPLETION_WAIT seconds, default 1).
# Installed as share/bash-completion/completions/harc; in a checkout:
#   source tools/cli/completion/harc.bash
_harc_live() {  # _harc_live HARC WHAT: topics | services | nodes | types
  local harc=$1 wait=${HARC_COMPLETION_WAIT:-1}
  case $2 in
    topics) "$harc" topic list --wait "$wait" 2>/dev/null ;;
    services) "$harc" service list --wait "$wait" 2>/dev/null ;;
    nodes) "$harc" node list --wait "$wait" 2>/dev/null | awk '{print $1}' | sed 's|^/||' ;;
    types) "$harc" interface list 2>/dev/null | sed -n 's/^    //p' ;;
  esac
}

_harc() {
  local harc=${COMP_WORDS[0]} cur=${COMP_WORDS[COMP_CWORD]}
  local cmd=${COMP_WORDS[1]:-} sub=${COMP_WORDS[2]:-} words=""
  COMPREPLY=()
  if [ "$COMP_CWORD" -eq 1 ]; then
    words=$("$harc" --help 2>/dev/null | sed -n 's/^  \([a-z]*\) .*/\1/p')
  elif [ "$COMP_CWORD" -eq 2 ]; then
    case $cmd in
      topic) words="list info echo hz bw delay pub type find" ;;
      node) words="list info" ;;
      param) words="list get set dump load" ;;
      service) words="list type call" ;;
      interface) words="list show" ;;
      bag) words="record play info" ;;
      launch) COMPREPLY=($(compgen -f -X '!*.yaml' -- "$cur") $(compgen -d -- "$cur")); return ;;
      run) words=$("$harc" run --list 2>/dev/null | sed -n 's/^\([a-z_0-9]*\)\b.*/\1/p' | sort -u) ;;
    esac
  elif [ "$COMP_CWORD" -eq 3 ]; then
    case "$cmd $sub" in
      "topic list" | "topic find") [ "$sub" = find ] && words=$(_harc_live "$harc" types) ;;
      "topic "*) words=$(_harc_live "$harc" topics) ;;
      "node info" | "param "*) words=$(_harc_live "$harc" nodes) ;;
      "service type" | "service call") words=$(_harc_live "$harc" services) ;;
      "interface show") words=$(_harc_live "$harc" types) ;;
      "bag play" | "bag info") COMPREPLY=($(compgen -f -- "$cur")); return ;;
      "bag record") words=$(_harc_live "$harc" topics) ;;
    esac
  elif [ "$COMP_CWORD" -eq 4 ]; then
    case "$cmd $sub" in
      "topic pub" | "service call") words=$(_harc_live "$harc" types) ;;
      "param load") COMPREPLY=($(compgen -f -- "$cur")); return ;;
    esac
  fi
  COMPREPLY=($(compgen -W "$words" -- "$cur"))
}
complete -F _harc harc
