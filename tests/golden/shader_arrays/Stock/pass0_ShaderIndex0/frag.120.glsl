#version 120

vec4 _72;

void main()
{
    gl_FragData[0] = vec4(vec4(1.0).x, vec4(1.0).y, vec4(1.0).z, vec4(1.0).w);
}

