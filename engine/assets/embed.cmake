# cmake -DINPUT=page.html -DTEMPLATE=x.cc.in -DOUTPUT=x.cc -P embed.cmake: the page as the
# string literal of the template's @KB_VIEWER_HTML@ (engine/CMakeLists.txt).
file(READ ${INPUT} KB_VIEWER_HTML)
string(FIND "${KB_VIEWER_HTML}" ")kbview\"" found)
if(NOT found EQUAL -1)
  message(FATAL_ERROR "${INPUT} holds the raw string's closing delimiter )kbview\"")
endif()
configure_file(${TEMPLATE} ${OUTPUT} @ONLY)
