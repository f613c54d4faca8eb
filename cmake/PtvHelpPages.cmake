# The man page ptv.1 and the bash completion of the command, both written from
# the command's own --help (so they cannot drift from it). Script mode:
#   cmake -DPTV=path/to/ptv -DOUT_DIR=dir -DVERSION=x.y.z -P PtvHelpPages.cmake
foreach(var PTV OUT_DIR VERSION)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "PtvHelpPages.cmake: -D${var}=... is required")
  endif()
endforeach()

function(help_of out)
  execute_process(COMMAND ${PTV} ${ARGN} --help OUTPUT_VARIABLE text RESULT_VARIABLE rc)
  if(rc)
    message(FATAL_ERROR "'${PTV} ${ARGN} --help' failed (${rc})")
  endif()
  string(REPLACE "${PTV}" "ptv" text "${text}")  # "Usage: /path/to/ptv ..." -> "Usage: ptv ..."
  set(${out} "${text}" PARENT_SCOPE)
endfunction()

# Help text as roff, kept as CLI11 lays it out (.nf): backslashes, dashes and
# lines that start with a dot or a quote escaped.
function(roff_literal out text)
  string(REPLACE "\\" "\\e" text "${text}")
  string(REPLACE "-" "\\-" text "${text}")
  string(REGEX REPLACE "(^|\n)([.'])" "\\1\\\\&\\2" text "${text}")
  set(${out} ".nf\n${text}\n.fi\n" PARENT_SCOPE)
endfunction()

help_of(top)
# The subcommands: the indented names under CLI11's SUBCOMMANDS: heading.
string(REGEX REPLACE ".*\n[Ss][Uu][Bb][Cc][Oo][Mm][Mm][Aa][Nn][Dd][Ss]:[ ]*\n" "" listing "${top}")
string(REGEX MATCHALL "(^|\n)  [a-z][a-z0-9-]*" names "${listing}")
set(commands "")
foreach(n IN LISTS names)
  string(STRIP "${n}" n)
  list(APPEND commands ${n})
endforeach()
if(NOT commands)
  message(FATAL_ERROR "PtvHelpPages.cmake: no subcommands found in '${PTV} --help'")
endif()

roff_literal(top_roff "${top}")
string(CONCAT man ".TH PTV 1 \"\" \"ptv ${VERSION}\" \"User Commands\"\n.SH NAME\nptv \\- particle tracking velocimetry and DEM for 2D granular silo flows\n"
        ".SH SYNOPSIS\n.B ptv\n\\fICOMMAND\\fR [\\fIOPTIONS\\fR] [\\fIARGUMENTS\\fR]\n.SH DESCRIPTION\n${top_roff}.SH COMMANDS\n")
set(cases "")
foreach(c IN LISTS commands)
  help_of(sub ${c})
  roff_literal(sub_roff "${sub}")
  string(APPEND man ".SS \"ptv ${c}\"\n${sub_roff}")
  string(REGEX MATCHALL "(-[A-Za-z],|--[a-z][a-z0-9-]*)" flags "${sub}")
  list(TRANSFORM flags REPLACE "," "")
  list(REMOVE_DUPLICATES flags)
  list(JOIN flags " " flags)
  string(APPEND cases "    ${c}) opts=\"${flags}\" ;;\n")
endforeach()
string(APPEND man ".SH SEE ALSO\nThe README and docs/ of libptv; \\fBptv COMMAND \\-\\-help\\fR.\n")
file(WRITE ${OUT_DIR}/ptv.1 "${man}")

list(JOIN commands " " command_words)
file(WRITE ${OUT_DIR}/ptv.bash
"# bash completion of ptv ${VERSION}, generated from 'ptv --help' (cmake/PtvHelpPages.cmake)
_ptv() {
  local cur=\${COMP_WORDS[COMP_CWORD]} opts=\"\"
  if [ \"\$COMP_CWORD\" -eq 1 ]; then
    COMPREPLY=(\$(compgen -W \"${command_words} --help --version\" -- \"\$cur\"))
    return
  fi
  case \${COMP_WORDS[1]} in
${cases}  esac
  if [[ \$cur == -* ]]; then
    COMPREPLY=(\$(compgen -W \"\$opts\" -- \"\$cur\"))
  else
    COMPREPLY=(\$(compgen -f -- \"\$cur\"))
  fi
}
complete -o filenames -o bashdefault -F _ptv ptv
")
