#version 120

uniform vec4 Globals[8];
void main()
{
    gl_FragData[0] = vec4(((Globals[4].xyz * Globals[5].x) * 0.5) + Globals[6].xyz, Globals[4].w);
}

