# Fails unless README (a file) holds EXAMPLE (a file) verbatim, as a fenced code block does.
file(READ ${README} readme)
file(READ ${EXAMPLE} example)
string(FIND "${readme}" "${example}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "${README} does not show ${EXAMPLE} as it is: copy the file into its "
                      "```cpp block")
endif()
