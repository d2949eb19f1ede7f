#version 120

varying vec4 v_COLOR0;

void main()
{
    gl_FragData[0] = v_COLOR0;
}

