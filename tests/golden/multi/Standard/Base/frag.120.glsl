#version 120

uniform vec4 Globals[7];
void main()
{
    gl_FragData[0] = Globals[4];
}

