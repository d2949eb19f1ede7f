#version 120

uniform vec4 Globals[2];
void main()
{
    gl_FragData[0] = vec4(Globals[0].xy, 0.0, 1.0);
}

