#version 120

uniform vec4 Globals[15];
void main()
{
    gl_FragData[0] = Globals[4].xyzw;
}

