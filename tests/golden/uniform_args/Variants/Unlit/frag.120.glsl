#version 120

uniform vec4 Globals[6];
void main()
{
    gl_FragData[0] = Globals[4] * (floor(8.0) * 0.125);
}

