#version 120

varying vec3 v_TEXCOORD0;

void main()
{
    gl_FragData[0] = vec4(v_TEXCOORD0, 1.0);
    gl_FragData[1] = vec4(0.5, 0.5, 0.5, 1.0);
}

