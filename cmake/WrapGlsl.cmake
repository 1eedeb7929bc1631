# Writes OUT: "#version 330 core" then the text of IN, so a GLSL include without a #version line
# (penumbra/gl/*.glsl) can be compiled alone by glslangValidator at build time.
file(READ "${IN}" content)
file(WRITE "${OUT}" "#version 330 core\n${content}")
