# SetaeMan.cmake: setae.1 from the program's own help text (cmake -P, run at build time).
# -DSETAE=<the setae program> -DHELP2MAN=<help2man> -DOUT=<setae.1> -DINC=<the include file>
# The man page is help2man's rendering of 'setae --help' and '--version', with a COMMANDS
# section holding 'setae help COMMAND' for every command, as the program prints it.
set(commands run compare material fit sweep formulas)
set(inc "[COMMANDS]\n")
foreach(c IN LISTS commands)
  execute_process(COMMAND ${SETAE} help ${c} OUTPUT_VARIABLE text RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "setae help ${c} failed (${rc})")
  endif()
  # roff: a backslash is \e, a line that starts with . or ' is guarded by \&
  string(REPLACE "\\" "\\e" text "${text}")
  string(REGEX REPLACE "(^|\n)([.'])" "\\1\\\\&\\2" text "${text}")
  string(APPEND inc ".SS setae ${c}\n.nf\n${text}.fi\n")
endforeach()
file(WRITE ${INC} "${inc}")
execute_process(COMMAND ${HELP2MAN} --no-info --no-discard-stderr
                        "--name=viscoelastic adhesive contact of fibrillar surfaces"
                        --include=${INC} --output=${OUT} ${SETAE}
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "help2man failed (${rc})")
endif()
